// The reference row of the speed target (issue 16, item 7): the grasp protocol written against
// ODE alone, with ODE's own box–box collision, no fingerforge code at all. A 30 mm cube of
// 50 g on a ground plane, two 10 × 10 × 50 mm box fingers on slider joints of a kinematic
// base, the same step (1 ms, dWorldStep), contact parameters (dContactApprox1, μ 0.4, soft
// ERP 0.2, CFM 1e-6), motor (50 N, 0.1 m/s) and phases as the framework's defaults
// (scenario.hpp ProtocolSpec): approach 20 mm at 0.1 m/s, close until both fingers rest
// (< 2 mm/s, at most 1 s), lift 50 mm at 0.1 m/s, hold 0.5 s. Each finger touches after
// 7.5 mm of travel, as in the bracket scenario. What a grasp costs when the engine does
// everything: the framework's perturbed bracket IFM grasp is measured against it.
#include "bare_ode.hpp"

#include <ode/ode.h>

#include <chrono>
#include <cmath>
#include <mutex>

namespace ff::bench {
namespace {

constexpr double kDt = 0.001, kMu = 0.4, kForce = 50, kSpeed = 0.1, kRest = 0.002;
constexpr int kMaxContacts = 8;

struct Pinch {
  dWorldID world = dWorldCreate();
  dSpaceID space = dSimpleSpaceCreate(nullptr);
  dJointGroupID contacts = dJointGroupCreate(0);
  dBodyID object = nullptr, base = nullptr, finger[2] = {nullptr, nullptr};
  dJointID slider[2] = {nullptr, nullptr};

  Pinch() {
    dWorldSetGravity(world, 0, 0, -9.81);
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
      c[i].surface.soft_cfm = 1e-6;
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

BareGrasp bare_ode_box_pinch() {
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
    Pinch w;
    end_phase(0);
    auto steps = [&](double vz, double motor, int n) {
      dBodySetLinearVel(w.base, 0, 0, vz);
      for (int i = 0; i < n; ++i, ++g.steps) w.step(motor);
    };
    steps(-kSpeed, 0, static_cast<int>(std::lround(0.02 / kSpeed / kDt)));  // approach
    end_phase(1);
    dBodySetLinearVel(w.base, 0, 0, 0);
    for (int i = 0; i < 1000; ++i) {  // close until both fingers rest
      w.step(kSpeed);
      ++g.steps;
      if (i > 10 && std::abs(dJointGetSliderPositionRate(w.slider[0])) < kRest &&
          std::abs(dJointGetSliderPositionRate(w.slider[1])) < kRest)
        break;
    }
    end_phase(2);
    steps(kSpeed, kSpeed, static_cast<int>(std::lround(0.05 / kSpeed / kDt)));  // lift
    end_phase(3);
    steps(0, kSpeed, static_cast<int>(std::lround(0.5 / kDt)));  // hold
    end_phase(4);
    g.object_lifted_m = dBodyGetPosition(w.object)[2] - 0.015;
  }
  g.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return g;
}

}  // namespace ff::bench
