// The reference row of the speed target (issue 16, item 7): the grasp protocol written against
// ODE alone, with ODE's own box–box collision, no fingerforge code at all. A 30 mm cube of
// 50 g on a ground plane, two 10 × 10 × 50 mm box fingers on slider joints of a kinematic
// base, the same step (1 ms, dWorldStep), contact parameters (dContactApprox1, μ 0.4, soft
// ERP 0.2, CFM 3e-8), motor (50 N, 0.1 m/s) and phases as the framework's defaults
// (scenario.hpp ProtocolSpec) with the framework's timing (grasp.cpp): approach 20 mm and lift
// 50 mm at 0.1 m/s, each with the base's cosine velocity ramps of 50 ms at both ends (250 and
// 550 steps); close, the fingers opening during the approach, until both fingers have moved
// less than 2 mm/s for 20 steps and 20 ms have passed (at most 1 s); hold 0.5 s. Each finger
// touches after 7.5 mm of travel, as in the bracket scenario. What a grasp costs when the
// engine does everything: the framework's perturbed bracket IFM grasp is measured against it.
#include "bare_ode.hpp"

#include <ode/ode.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <numbers>

namespace ff::bench {
namespace {

constexpr double kDt = 0.001, kMu = 0.4, kForce = 50, kSpeed = 0.1, kRest = 0.002, kRamp = 0.05;
constexpr int kMaxContacts = 8;

// Distance covered after t along a move of d at top speed v with cosine velocity ramps of kRamp
// at both ends: the framework's base profile (grasp.cpp SmoothMove), written out here because
// this file uses no fingerforge code. Its duration is d / v + kRamp.
double ramped_distance(double d, double v, double t) {
  const double T = d / v + kRamp;
  auto ramp = [&](double u) { return v / 2 * (u - kRamp / std::numbers::pi * std::sin(std::numbers::pi * u / kRamp)); };
  if (t <= 0) return 0;
  if (t >= T) return d;
  if (t < kRamp) return ramp(t);
  if (t > T - kRamp) return d - ramp(T - t);
  return v * kRamp / 2 + v * (t - kRamp);
}

struct Pinch {
  dWorldID world = dWorldCreate();
  dSpaceID space = dSimpleSpaceCreate(nullptr);
  dJointGroupID contacts = dJointGroupCreate(0);
  dBodyID object = nullptr, base = nullptr, finger[2] = {nullptr, nullptr};
  dJointID slider[2] = {nullptr, nullptr};

  explicit Pinch(bool auto_disable) {
    dWorldSetGravity(world, 0, 0, -9.81);
    if (auto_disable) {
      dWorldSetAutoDisableFlag(world, 1);
      dWorldSetAutoDisableLinearThreshold(world, 2e-5);
      dWorldSetAutoDisableAngularThreshold(world, 0.1 * std::numbers::pi / 180);
      dWorldSetAutoDisableSteps(world, 20);
      dWorldSetAutoDisableTime(world, 0);
    }
    dWorldSetERP(world, 0.2);
    dWorldSetCFM(world, 1e-10);
    dWorldSetContactSurfaceLayer(world, 0.00005);
    dCreatePlane(space, 0, 0, 1, 0);
    object = box_body(0.03, 0.03, 0.03, 0.05, 0, 0, 0.015);
    // base 20 mm above the grasp height (the approach), fingers 7.5 mm off the cube's faces
    base = dBodyCreate(world);
    dBodySetKinematic(base);
    dBodySetPosition(base, 0, 0, 0.055 + 0.02);
    for (int side = 0; side < 2; ++side) {
      const double s = side == 0 ? -1 : 1;
      finger[side] = box_body(0.01, 0.01, 0.05, 0.05, s * (0.015 + 0.0075 + 0.005), 0, 0.04 + 0.02);
      slider[side] = dJointCreateSlider(world, nullptr);
      dJointAttach(slider[side], finger[side], base);
      dJointSetSliderAxis(slider[side], -s, 0, 0);
      dJointSetSliderParam(slider[side], dParamLoStop, 0.0);
      dJointSetSliderParam(slider[side], dParamHiStop, 0.01);
    }
  }
  ~Pinch() {
    dJointGroupDestroy(contacts);
    dSpaceDestroy(space);
    dWorldDestroy(world);
  }
  dBodyID box_body(double lx, double ly, double lz, double mass, double x, double y, double z) {
    dBodyID b = dBodyCreate(world);
    dMass m;
    dMassSetBoxTotal(&m, mass, lx, ly, lz);
    dBodySetMass(b, &m);
    dBodySetPosition(b, x, y, z);
    dGeomSetBody(dCreateBox(space, lx, ly, lz), b);
    return b;
  }
  static void near(void* data, dGeomID a, dGeomID b) {
    auto* p = static_cast<Pinch*>(data);
    dContact c[kMaxContacts];
    const int n = dCollide(a, b, kMaxContacts, &c[0].geom, sizeof(dContact));
    for (int i = 0; i < n; ++i) {
      c[i].surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
      c[i].surface.mu = kMu;
      c[i].surface.soft_erp = 0.2;
      c[i].surface.soft_cfm = 3e-8;
      dJointAttach(dJointCreateContact(p->world, p->contacts, &c[i]), dGeomGetBody(a), dGeomGetBody(b));
    }
  }
  void step(double motor_speed) {
    for (int side = 0; side < 2; ++side) {
      dJointSetSliderParam(slider[side], dParamVel, motor_speed);
      dJointSetSliderParam(slider[side], dParamFMax, kForce);
    }
    dSpaceCollide(space, this, &near);
    dWorldStep(world, kDt);
    dJointGroupEmpty(contacts);
  }
};

}  // namespace

BareGrasp bare_ode_box_pinch(bool ode_auto_disable) {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
  dAllocateODEDataForThread(dAllocateMaskAll);
  const auto t0 = std::chrono::steady_clock::now();
  BareGrasp g;
  // phase k ends now: its wall time and steps since the previous one ended
  auto t_phase = t0;
  long steps_phase = 0;
  auto end_phase = [&](int k) {
    const auto now = std::chrono::steady_clock::now();
    g.phase_ms[k] = std::chrono::duration<double, std::milli>(now - t_phase).count();
    g.phase_steps[k] = g.steps - steps_phase;
    t_phase = now;
    steps_phase = g.steps;
  };
  {
    Pinch w(ode_auto_disable);
    end_phase(0);
    // the base moved by dz (signed) on the ramped profile, the finger motors at `motor`
    auto move = [&](double dz, double motor) {
      const double d = std::abs(dz), sign = dz < 0 ? -1 : 1;
      const long n = static_cast<long>(std::ceil((d / kSpeed + kRamp) / kDt));
      for (long i = 0; i < n; ++i, ++g.steps) {
        const double v = (ramped_distance(d, kSpeed, (i + 1) * kDt) - ramped_distance(d, kSpeed, i * kDt)) / kDt;
        dBodySetLinearVel(w.base, 0, 0, sign * v);
        w.step(motor);
      }
      dBodySetLinearVel(w.base, 0, 0, 0);
    };
    move(-0.02, -kSpeed);  // approach, the fingers held open
    end_phase(1);
    double q_prev[2] = {dJointGetSliderPosition(w.slider[0]), dJointGetSliderPosition(w.slider[1])};
    for (int i = 0, still = 0; i < 1000; ++i) {  // close until both fingers rest
      w.step(kSpeed);
      ++g.steps;
      const double q[2] = {dJointGetSliderPosition(w.slider[0]), dJointGetSliderPosition(w.slider[1])};
      const double qd = std::max(std::abs(q[0] - q_prev[0]), std::abs(q[1] - q_prev[1])) / kDt;
      q_prev[0] = q[0];
      q_prev[1] = q[1];
      still = qd < kRest ? still + 1 : 0;
      if (still >= 20 && (i + 1) * kDt > 0.02) break;
    }
    end_phase(2);
    move(0.05, kSpeed);  // lift
    end_phase(3);
    for (long i = 0; i < std::lround(0.5 / kDt); ++i, ++g.steps) w.step(kSpeed);  // hold
    end_phase(4);
    g.object_lifted_m = dBodyGetPosition(w.object)[2] - 0.015;
  }
  g.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return g;
}

}  // namespace ff::bench
