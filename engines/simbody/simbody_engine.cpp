// The Simbody engine (built as C++17: Simbody.h does not compile as C++20). Bodies are Simbody
// mobilized bodies integrated by an error-controlled integrator. Contact is compliant, on core's
// contact points (sdk/contact.hpp): at every force evaluation of the integrator the world asks
// its ContactQuery for every surface sample inside another body's field and applies, at each,
//   normal force   f_n = (E/h)·A·(δ·(1 + 3/2·c·δ̇) + τ·δ̇), ≥ 0    elastic foundation of a layer
//                  of modulus E and thickness h under the sample's area A, Hunt–Crossley damping
//                  c, and the layer's own damping time constant τ (layer_time_constant_ms);
//   friction       f_t = −k_t·(u + τ·v_t) − (μ·f_n/v_s)·v_t, its length capped at μ·f_n: Coulomb with
//                  a stick spring. u is the tangential stretch between the two material points
//                  that were together when the sample stuck (its anchor, kept per sample from
//                  step to step, slid back at each step's end to where the spring pulls μ·f_n
//                  when it pulled harder); k_t = stick_stiffness_ratio·(E/h)·A. Without the
//                  spring (ratio 0) the law is viscous below v_s and a held part creeps at
//                  about v_s·(tangential load)/(μ·normal load): a wedged peg slid out of its
//                  V-groove and a pinched 50 g wall slipped 3 mm, where Coulomb holds both.
// Simbody's own contact subsystem is not used. The integrator evaluates forces some 100–200
// times per millisecond of a stiff grasp, and finding the points afresh at each was what a grasp
// cost (70 % of 125 s for the cube); so a pair's samples are carried with its bodies until they
// have moved contact_tracking_mm relative to each other (ContactQuery::find_tracked), then found
// again: a contact a sample makes in between starts at most that deep. Every sample, not a
// reduced manifold: an elastic foundation is a sum over the touching area, and a manifold's few
// points, re-picked as the part moves, made the force jump (twice the integrator's rejected
// steps) and turned a peg at rest in its imprint at 0.09 rad/s.
//
// Mapping of the scenario's contact material (docs/engines.md):
//   μ (per pair of roles) → the pair's μ itself;
//   restitution e         → c = (1 − e)/impact_speed (Hunt–Crossley: e ≈ 1 − c·v at impact speed v);
//   stiffness             → E/h (settings elastic_modulus_mpa, layer_thickness_mm): pressure = E·δ/h.
#include <Simbody.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "fingerforge/sdk/contact_reduction.hpp"
#include "fingerforge/sdk/friction_anchors.hpp"
#include "fingerforge/sdk/engine.hpp"
#include "fingerforge/sdk/engine_settings.hpp"
#include "fingerforge/sdk/finger_coupling.hpp"
#include "fingerforge/sdk/number_text.hpp"
#include "fingerforge/sdk/plugin.hpp"

namespace {

using ff::BodyRole;
using ff::Pose;

// The settings (docs/engines.md): the fields here, their keys, defaults and ranges in
// settings_table() below.
struct Settings {
  double elastic_modulus;      // Pa
  double layer_thickness;      // m
  double impact_speed;         // m/s: the speed at which the restitution is met
  double transition_velocity;  // m/s (Simbody's default 10 mm/s)
  double accuracy;
  std::string integrator;
  double motor_band;  // m/s: speed error at which the finger motor saturates
  double coupling_gain;
  double coupling_stiffness;
  double coupling_damping;
  double stop_stiffness;         // N/m: the joint-travel stops
  double contact_tracking_m;     // see ContactQuery::find_tracked
  double stick_stiffness_ratio;  // tangential stick spring / normal stiffness (0: viscous friction only)
  double layer_time_constant;    // s: the layer's damping c = k·τ, normal and stick spring
};

const std::vector<ff::SettingSpec<Settings>>& settings_table() {
  static const std::vector<ff::SettingSpec<Settings>> table = [] {
    std::vector<ff::SettingSpec<Settings>> t{
        {"elastic_modulus_mpa", "10", 1e-3, 1e6, 1e6, &Settings::elastic_modulus},
        {"layer_thickness_mm", "1", 1e-3, 100, 1e-3, &Settings::layer_thickness},
        {"impact_speed_m_s", "0.1", 1e-3, 100, 1, &Settings::impact_speed},
        {"transition_velocity_mm_s", "10", 1e-3, 1e4, 1e-3, &Settings::transition_velocity},
        {"accuracy", "1e-2", 1e-8, 0.1, 1, &Settings::accuracy},
        {"integrator", "semi-explicit-euler2", 0, 0, 1, &Settings::integrator, {"rk-merson", "rk3", "semi-explicit-euler2", "cpodes"}},
        {"motor_band_mm_s", "50", 1e-3, 1e4, 1e-3, &Settings::motor_band},
        {"stop_stiffness_n_m", "1e5", 1, 1e9, 1, &Settings::stop_stiffness},
        {"stick_stiffness_ratio", "1", 0, 100, 1, &Settings::stick_stiffness_ratio},
        {"layer_time_constant_ms", "0.1", 0, 100, 1e-3, &Settings::layer_time_constant}};
    ff::add_shared_settings(t);
    return t;
  }();
  return table;
}

Settings parse(const std::map<std::string, std::string>& given) { return ff::parse_settings(settings_table(), given, "simbody"); }

SimTK::Vec3 to_simtk(const ff::Vec3& v) { return SimTK::Vec3(v.x(), v.y(), v.z()); }
ff::Vec3 from_simtk(const SimTK::Vec3& v) { return ff::Vec3(v[0], v[1], v[2]); }
SimTK::Transform to_simtk(const Pose& X) {
  SimTK::Mat33 R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = X.linear()(i, j);
  return SimTK::Transform(SimTK::Rotation(R, true), to_simtk(ff::Vec3(X.translation())));
}
Pose from_simtk(const SimTK::Transform& X) {
  Pose P = Pose::Identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) P.linear()(i, j) = X.R().asMat33()(i, j);
  P.translation() = from_simtk(X.p());
  return P;
}

class SimbodyWorld;

// The finger motors and the rack, as generalized forces on the two slider joints.
class FingerDrive : public SimTK::Force::Custom::Implementation {
 public:
  explicit FingerDrive(const SimbodyWorld* w) : world_(w) {}
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector& mobility_forces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  const SimbodyWorld* world_;
};

// Core's contacts as forces on the bodies, evaluated at every state the integrator visits.
class ContactForces : public SimTK::Force::Custom::Implementation {
 public:
  explicit ContactForces(const SimbodyWorld* w) : world_(w) {}
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector&) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  const SimbodyWorld* world_;
};

class SimbodyWorld;
using SimbodyModel = ff::SettingsModel<Settings, SimbodyWorld>;  // the settings parsed once, for every world

// A world's multibody system is its own (its force elements call back into the world); the
// topology (which bodies, the fingers' sliders on the base) is the model description's.
class SimbodyWorld final : public ff::World {
 public:
  explicit SimbodyWorld(std::shared_ptr<const SimbodyModel> model)
  try : model_(std::move(model)), desc_(model_->desc()), set_(model_->settings()), matter_(system_), forces_(system_) {
    const ff::ModelDesc& d = desc_;
    system_.setUpDirection(SimTK::ZAxis);
    SimTK::Force::UniformGravity(forces_, matter_, to_simtk(d.gravity_W));
    dissipation_ = (1 - std::clamp(d.material.restitution, 0.0, 1.0)) / set_.impact_speed;
    mobods_.resize(d.bodies.size());
    for (std::size_t i = 0; i < d.bodies.size(); ++i) {
      const ff::BodyDesc& bd = d.bodies[i];
      const int id = static_cast<int>(i);
      if (id == d.finger_left || id == d.finger_right) continue;  // on sliders, after the base
      if (bd.role == BodyRole::GripperBase) {
        SimTK::MobilizedBody::Free base(matter_.Ground(), SimTK::Transform(), rigid(bd, 1.0), SimTK::Transform());
        base_motion_ = SimTK::Motion::Steady(base, 0);
        mobods_[i] = base.getMobilizedBodyIndex();
      } else if (bd.dynamic) {
        SimTK::MobilizedBody::Free body(matter_.Ground(), SimTK::Transform(), rigid(bd, 0), SimTK::Transform());
        mobods_[i] = body.getMobilizedBodyIndex();
      } else {
        mobods_[i] = SimTK::GroundIndex;
      }
    }
    if (d.base >= 0) add_fingers();
    if (d.base >= 0) drive_ = SimTK::Force::Custom(forces_, new FingerDrive(this));
    if (d.contact_model) contact_force_ = SimTK::Force::Custom(forces_, new ContactForces(this));
    X_WB_.resize(d.bodies.size(), Pose::Identity());

    system_.realizeTopology();
    default_state_ = system_.getDefaultState();
    reset(desc_.initial_poses());
  } catch (const SimTK::Exception::Base& e) {
    throw std::runtime_error(std::string("simbody: ") + e.what());
  }

  // What a world carries from one grasp to the next is its multibody system (bodies, sliders,
  // force elements, realized topology) and this object's buffers; the state starts again from
  // the system's default state and the integrator is made again (it keeps step-size history).
  // The fingers' entries of X_WB are not read: a finger sits on its slider at q = 0 (open).
  void reset(const std::vector<Pose>& X_WB) override {
    desc_.check_poses(X_WB);
    X_W0_ = X_WB;
    state_ = default_state_;
    for (std::size_t i = 0; i < desc_.bodies.size(); ++i) {
      const int id = static_cast<int>(i);
      if (id == desc_.finger_left || id == desc_.finger_right || mobods_[i] == SimTK::GroundIndex) continue;
      mobod(id).setQToFitTransform(state_, to_simtk(X_WB[i]));
    }
    base_v_ = base_w_ = ff::Vec3::Zero();
    motor_speed_ = motor_force_ = 0;
    contacts_.clear();
    anchors_.clear();
    query_.reset();
    if (desc_.contact_model) query_ = desc_.contact_model->make_query();
    make_integrator();
    restart();
  }

  ~SimbodyWorld() override {
    if (std::getenv("FF_SIMBODY_STATS"))
      std::fprintf(stderr, "simbody: %d steps taken, %d attempted, %d realizations, %zu contact samples\n", integ_->getNumStepsTaken(),
                   integ_->getNumStepsAttempted(), integ_->getNumRealizations(), points_.size());
  }
  void set_base_velocity(const ff::Vec3& v, const ff::Vec3& w) override {
    if (desc_.base < 0 || (v == base_v_ && w == base_w_)) return;
    base_v_ = v;
    base_w_ = w;
    // Free mobilizer rates: angular velocity, then linear velocity of the origin, both in Ground
    SimTK::State& s = integ_->updAdvancedState();
    for (int k = 0; k < 3; ++k) {
      base_motion_.setOneRate(s, SimTK::MobilizerUIndex(k), w[k]);
      base_motion_.setOneRate(s, SimTK::MobilizerUIndex(3 + k), v[k]);
    }
    integ_->reinitialize(SimTK::Stage::Instance, false);
  }
  void set_finger_motor(double speed, double force) override {
    if (speed == motor_speed_ && force == motor_force_) return;
    motor_speed_ = speed;
    motor_force_ = force;
    // the drive's force changes without the state knowing: drop cached forces and restart
    integ_->updAdvancedState().invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
    integ_->reinitialize(SimTK::Stage::Dynamics, false);
  }
  void set_finger_position(double q) override {
    anchors_.clear();
    state_ = integ_->getState();
    for (int side = 0; side < 2; ++side) slider(side).setOneQ(state_, SimTK::MobilizerQIndex(0), q);
    restart();
  }
  void set_body_pose(int id, const Pose& X_WB) override {
    anchors_.clear();
    if (mobods_[id] == SimTK::GroundIndex) return;
    state_ = integ_->getState();
    mobod(id).setQToFitTransform(state_, to_simtk(X_WB));
    mobod(id).setUToFitVelocity(state_, SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0)));
    restart();
  }

  void step() override {
    const double t_next = integ_->getTime() + desc_.time_step_s;
    // The scheduled-event time makes the integrator land on t_next exactly (no interpolation).
    // After (re)initialization the first call only reports the start of a continuous interval
    // and does not advance, hence the loop.
    for (int guard = 0; integ_->getTime() < t_next - 1e-15; ++guard) {
      if (guard > 3) throw std::runtime_error("simbody: the integrator does not advance at t = " + std::to_string(integ_->getTime()) + " s");
      integ_->stepTo(t_next, t_next);
    }
    const SimTK::State& s = integ_->getState();
    system_.realize(s, SimTK::Stage::Acceleration);
    read_contacts(s);
  }
  ff::BodyState body_state(int id) const override {
    ff::BodyState st;
    if (mobods_[id] == SimTK::GroundIndex) {
      st.X_WB = X_W0_[id];
      return st;
    }
    const SimTK::State& s = integ_->getState();
    const SimTK::MobilizedBody& b = mobod(id);
    st.X_WB = from_simtk(b.getBodyTransform(s));
    const SimTK::SpatialVec V = b.getBodyVelocity(s);
    st.w_WB = from_simtk(V[0]);
    st.v_WB = from_simtk(V[1]);
    return st;
  }
  double finger_position(int side) const override { return slider(side).getOneQ(integ_->getState(), SimTK::MobilizerQIndex(0)); }
  const std::vector<ff::Contact>& contacts() const override { return contacts_; }

  // for FingerDrive
  void drive(const SimTK::State& s, SimTK::Vector& mobility_forces) const {
    const double qL = slider(0).getOneQ(s, SimTK::MobilizerQIndex(0)), qR = slider(1).getOneQ(s, SimTK::MobilizerQIndex(0));
    const double uL = slider(0).getOneU(s, SimTK::MobilizerUIndex(0)), uR = slider(1).getOneU(s, SimTK::MobilizerUIndex(0));
    const ff::RackDrive r =
        ff::rack_drive(motor_speed_, set_.coupling_gain, set_.coupling_stiffness, set_.coupling_damping, qL, qR, uL, uR);
    // A velocity-controlled motor with a force limit: full force once the speed error exceeds
    // the band (a blocked finger pushes with the grip force), proportional inside it.
    auto motor = [&](double target, double u) {
      return motor_force_ * std::clamp((target - u) / set_.motor_band, -1.0, 1.0);
    };
    // the rack force acts along the left finger's closing axis: +q for the left, −q for the right
    slider(0).applyOneMobilityForce(s, SimTK::MobilizerUIndex(0), motor(r.v_left, uL) + r.force_N, mobility_forces);
    slider(1).applyOneMobilityForce(s, SimTK::MobilizerUIndex(0), motor(r.v_right, uR) - r.force_N, mobility_forces);
  }

 private:
  SimTK::Body::Rigid rigid(const ff::BodyDesc& bd, double fallback_mass) const {
    const double m = bd.mass_kg > 0 ? bd.mass_kg : fallback_mass;
    const SimTK::Vec3 c = to_simtk(bd.p_BBcm);
    const ff::Mat3 I = bd.mass_kg > 0 ? bd.I_Bcm : ff::Mat3(ff::Mat3::Identity() * 1e-3);
    // the six-moment constructor (Inertia from a Mat33 trips GCC's -Warray-bounds inside Simbody's headers)
    const SimTK::Inertia I_cm(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2));
    return SimTK::Body::Rigid(SimTK::MassProperties(m, c, I_cm.shiftFromMassCenter(c, m)));
  }

  // Each finger on a slider whose axis (x of the joint frames) is its closing direction.
  void add_fingers() {
    const Pose X_WG = desc_.bodies[desc_.base].X_WB;
    const ff::Vec3 axis_G = desc_.closing_axis_B.normalized();
    for (int side = 0; side < 2; ++side) {
      const int id = side == 0 ? desc_.finger_left : desc_.finger_right;
      const ff::BodyDesc& bd = desc_.bodies[id];
      const Pose X_GF = X_WG.inverse() * bd.X_WB;
      const SimTK::Rotation R_GJ(SimTK::UnitVec3(to_simtk(ff::Vec3(side == 0 ? axis_G : ff::Vec3(-axis_G)))), SimTK::XAxis);
      const SimTK::Transform X_GJ(R_GJ, to_simtk(ff::Vec3(X_GF.translation())));
      const SimTK::Transform X_FM = to_simtk(X_GF).invert() * X_GJ;  // the joint frame on the finger
      SimTK::MobilizedBody::Slider s(mobod(desc_.base), X_GJ, rigid(bd, 0.05), X_FM);
      mobods_[id] = s.getMobilizedBodyIndex();
      slider_[side] = s.getMobilizedBodyIndex();
      SimTK::Force::MobilityLinearStop(forces_, s, SimTK::MobilizerQIndex(0), set_.stop_stiffness, 0.5, 0.0, desc_.travel_m);
    }
  }

  void make_integrator() {
    if (set_.integrator == "rk3") integ_ = std::make_unique<SimTK::RungeKutta3Integrator>(system_);
    else if (set_.integrator == "semi-explicit-euler2") integ_ = std::make_unique<SimTK::SemiExplicitEuler2Integrator>(system_);
    else if (set_.integrator == "cpodes") integ_ = std::make_unique<SimTK::CPodesIntegrator>(system_);
    else integ_ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system_);
    integ_->setAccuracy(set_.accuracy);
    integ_->setMaximumStepSize(desc_.time_step_s);
    integ_->setAllowInterpolation(false);
  }
  void restart() {
    system_.realizeModel(state_);
    for (int k = 0; k < 3 && desc_.base >= 0; ++k) {
      base_motion_.setOneRate(state_, SimTK::MobilizerUIndex(k), base_w_[k]);
      base_motion_.setOneRate(state_, SimTK::MobilizerUIndex(3 + k), base_v_[k]);
    }
    integ_->initialize(state_);
  }

  const SimTK::MobilizedBody& mobod(int id) const { return matter_.getMobilizedBody(mobods_[id]); }
  SimTK::MobilizedBody& mobod(int id) { return matter_.updMobilizedBody(mobods_[id]); }
  const SimTK::MobilizedBody& slider(int side) const { return matter_.getMobilizedBody(slider_[side]); }

  // The bodies' poses and velocities in a state, for the contact query (static bodies at rest
  // at their given pose).
  void body_motion(const SimTK::State& s) const {
    V_WB_.resize(desc_.bodies.size());
    for (std::size_t i = 0; i < desc_.bodies.size(); ++i) {
      if (mobods_[i] == SimTK::GroundIndex) {
        X_WB_[i] = X_W0_[i];
        V_WB_[i] = SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0));
        continue;
      }
      const SimTK::MobilizedBody& b = mobod(static_cast<int>(i));
      X_WB_[i] = from_simtk(b.getBodyTransform(s));
      V_WB_[i] = b.getBodyVelocity(s);
    }
  }
  ff::Vec3 point_velocity(int id, const ff::Vec3& p_W) const {
    if (id < 0) return ff::Vec3::Zero();
    const ff::Vec3 w = from_simtk(V_WB_[id][0]), v = from_simtk(V_WB_[id][1]);
    return v + w.cross(p_W - X_WB_[id].translation());
  }
  // The elastic foundation's normal stiffness under a point's area, N/m.
  double normal_stiffness(const ff::ContactPoint& p) const { return set_.elastic_modulus / set_.layer_thickness * p.area_m2; }
  // The force on body a at contact point i of points_ (module comment: elastic foundation,
  // Hunt–Crossley damping, Coulomb friction with a stick spring).
  ff::Vec3 sample_force(std::size_t i) const {
    const ff::ContactPoint& p = points_[i];
    const ff::Vec3 v = point_velocity(p.body_a, p.p_W) - point_velocity(p.body_b, p.p_W);
    const double vn = v.dot(p.n_W);  // > 0: separating
    const double k_n = normal_stiffness(p);
    // Hunt–Crossley's damping vanishes with the depth, so a resting part chatters on the layer
    // by a micrometre, which walks stuck points downhill; the layer's own damping (k·τ) stops it
    const double fn = std::max(0.0, k_n * (p.depth_m * (1 - 1.5 * dissipation_ * vn) - set_.layer_time_constant * vn));
    const ff::Vec3 vt = v - vn * p.n_W;
    const double cap = desc_.mu_between(p.body_a, p.body_b) * fn;
    // viscous below the transition speed, and the stuck points' spring when the sample has an anchor
    ff::Vec3 ft = -(cap / set_.transition_velocity) * vt;
    if (const ff::FrictionAnchor* an = anchors_.find(points_, i))
      ft -= set_.stick_stiffness_ratio * k_n * (ff::FrictionAnchors::stretch(p, *an, X_WB_) + set_.layer_time_constant * vt);
    const double len = ft.norm();
    if (len > cap) ft *= cap / len;
    return fn * p.n_W + ft;
  }
  // At the end of a step (an accepted state, X_WB_ and points_ of it): every point in contact
  // gets an anchor — its sample's old one, slid back along the stretch to where the spring
  // pulls with μ·f_n if it pulled harder (the points slipped), or a new one where it is now.
  // A resting part on its elastic layer chatters by a micrometre (Hunt–Crossley damping
  // vanishes with the depth), so samples leave contact for a few steps and come back where
  // they were: their anchors are kept for FrictionAnchors::kIdleSteps.
  void update_anchors() {
    anchors_.update(points_, X_WB_, [&](std::size_t i, ff::FrictionAnchor& an, const ff::FrictionAnchor& fresh) {
      const ff::ContactPoint& p = points_[i];
      if (set_.stick_stiffness_ratio <= 0) {
        an = fresh;
        return;
      }
      const ff::Vec3 u = ff::FrictionAnchors::stretch(p, an, X_WB_);
      const double k_n = normal_stiffness(p);
      const double cap = desc_.mu_between(p.body_a, p.body_b) * k_n * p.depth_m;  // μ × the elastic normal force
      const double pull = set_.stick_stiffness_ratio * k_n * u.norm();
      if (pull > cap) {
        const Pose X_WBb = ff::FrictionAnchors::pose(X_WB_, p.body_b);
        an.s_B = X_WBb.inverse() * ff::Vec3(X_WBb * an.s_B + u * (1 - cap / pull));
      }
    });
  }

 public:
  // for ContactForces
  void apply_contacts(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces) const {
    body_motion(s);
    query_->find_tracked(X_WB_, false, set_.contact_tracking_m, points_);
    // summed per body as a force and a moment about its origin (thousands of points, one
    // spatial force per body handed to Simbody)
    F_W_.assign(desc_.bodies.size(), ff::Vec3::Zero());
    M_W_.assign(desc_.bodies.size(), ff::Vec3::Zero());
    for (std::size_t i = 0; i < points_.size(); ++i) {
      const ff::ContactPoint& p = points_[i];
      const ff::Vec3 f = sample_force(i);
      for (int side = 0; side < 2; ++side) {
        const int id = side == 0 ? p.body_a : p.body_b;
        if (id < 0) continue;
        const ff::Vec3 f_on = side == 0 ? f : ff::Vec3(-f);
        F_W_[id] += f_on;
        M_W_[id] += (p.p_W - X_WB_[id].translation()).cross(f_on);
      }
    }
    for (std::size_t id = 0; id < desc_.bodies.size(); ++id)
      if (mobods_[id] != SimTK::GroundIndex)
        mobod(static_cast<int>(id)).applyBodyForce(s, SimTK::SpatialVec(to_simtk(M_W_[id]), to_simtk(F_W_[id])), body_forces);
  }

 private:
  // The contacts of the state just reached, for reports: the same points and forces as the
  // force element applies.
  void read_contacts(const SimTK::State& s) {
    contacts_.clear();
    if (!query_) return;
    body_motion(s);
    query_->find_tracked(X_WB_, false, set_.contact_tracking_m, points_);
    // The query lists each pair's samples together; report each pair as at most kReportPoints
    // points (the constraint engines' manifold size), so records and the wrench-space index see
    // comparable contact sets: the deepest sample, then the farthest from those kept, each
    // carrying the summed force of the samples nearest to it, at their force-weighted centre,
    // with their force-weighted normal and their largest depth.
    for (std::size_t first = 0; first < points_.size();) {
      std::size_t end = first;
      while (end < points_.size() && points_[end].body_a == points_[first].body_a && points_[end].body_b == points_[first].body_b) ++end;
      report_pair(first, end);
      first = end;
    }
    update_anchors();
  }
  void report_pair(std::size_t first, std::size_t end) {
    const std::size_t n = end - first;
    auto at = [&](std::size_t i) -> const ff::ContactPoint& { return points_[first + i]; };
    ff::pick_spread_points(
        n, kReportPoints, [&](std::size_t i) { return at(i).depth_m; },
        [&](std::size_t i, std::size_t j) { return (at(i).p_W - at(j).p_W).squaredNorm(); }, pick_dist_, picked_);
    const std::size_t base = contacts_.size();
    std::vector<double>& weight = pick_dist_;  // reused: the summed normal force per reported point
    weight.assign(picked_.size(), 0.0);
    for (std::size_t k = 0; k < picked_.size(); ++k) {
      ff::Contact c;
      c.body_a = at(0).body_a;
      c.body_b = at(0).body_b;
      c.p_W = c.n_W = c.f_a_W = ff::Vec3::Zero();
      contacts_.push_back(c);
    }
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t nearest = 0;
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < picked_.size(); ++k) {
        const double d = (at(i).p_W - at(picked_[k]).p_W).squaredNorm();
        if (d < best) best = d, nearest = k;
      }
      const ff::Vec3 f = sample_force(first + i);
      const double fn = std::max(f.dot(at(i).n_W), 1e-12);
      ff::Contact& c = contacts_[base + nearest];
      c.f_a_W += f;
      c.n_W += fn * at(i).n_W;
      c.p_W += fn * at(i).p_W;
      c.depth_m = std::max(c.depth_m, at(i).depth_m);
      weight[nearest] += fn;
    }
    for (std::size_t k = 0; k < picked_.size(); ++k) {
      ff::Contact& c = contacts_[base + k];
      c.p_W /= weight[k];
      c.n_W.normalize();
    }
  }

  std::shared_ptr<const SimbodyModel> model_;
  const ff::ModelDesc& desc_;
  const Settings& set_;
  std::vector<Pose> X_W0_;  // the poses of the last reset (the static bodies' until the next)
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  SimTK::Force::Custom drive_, contact_force_;
  SimTK::Motion::Steady base_motion_;
  std::vector<SimTK::MobilizedBodyIndex> mobods_;
  SimTK::MobilizedBodyIndex slider_[2];
  SimTK::State default_state_, state_;
  std::unique_ptr<SimTK::Integrator> integ_;
  ff::Vec3 base_v_ = ff::Vec3::Zero(), base_w_ = ff::Vec3::Zero();
  double motor_speed_ = 0, motor_force_ = 0;
  std::vector<ff::Contact> contacts_;
  double dissipation_ = 0;  // Hunt–Crossley c, s/m
  std::unique_ptr<ff::ContactQuery> query_;
  // scratch of the contact evaluation (the integrator calls it through const force elements)
  mutable std::vector<Pose> X_WB_;
  mutable std::vector<SimTK::SpatialVec> V_WB_;
  mutable std::vector<ff::ContactPoint> points_;
  std::vector<double> pick_dist_;     // report_pair's scratch
  std::vector<std::size_t> picked_;
  static constexpr std::size_t kReportPoints = 8;
  mutable std::vector<ff::Vec3> F_W_, M_W_;  // per body: the contacts' force, and moment about its origin
  // Friction anchors of the samples in contact at the last step's end (update_anchors).
  ff::FrictionAnchors anchors_;

};

void ContactForces::calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                              SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const {
  world_->apply_contacts(s, body_forces);
}

void FingerDrive::calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                            SimTK::Vector& mobility_forces) const {
  world_->drive(s, mobility_forces);
}

class SimbodyEngine final : public ff::Engine {
 public:
  std::map<std::string, std::string> default_settings() const override { return ff::setting_defaults(settings_table()); }
  double friction_transition_velocity_m_s(const std::map<std::string, std::string>& settings) const override {
    return parse(settings).transition_velocity;  // used by the regularized branch only; Simbody sticks (stick spring)
  }
  std::string contact_handling() const override { return "core field contacts as a compliant force (elastic foundation, Hunt-Crossley, Coulomb friction with a stick spring)"; }
  std::shared_ptr<const ff::Model> compile(const ff::ModelDesc& d) const override {
    return std::make_shared<SimbodyModel>(d, settings_table(), "simbody");
  }
};

const char* const kCaps[] = {"core-contacts", "compliant-contact", "stiction", "kinematic-base", "coupled-fingers",
                             "contact-forces", nullptr};

}  // namespace

FINGERFORGE_PLUGIN(FF_PLUGIN_ENGINE, "simbody", "0.1.0",
                   "Simbody 3.7: compliant force on core contacts, error-controlled integration",
                   SimbodyEngine, kCaps)
