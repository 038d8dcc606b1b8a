// The Simbody engine (built as C++17: Simbody.h does not compile as C++20). Bodies are Simbody
// mobilized bodies integrated by an error-controlled integrator; contact is Simbody's own
// compliant contact (CompliantContactSubsystem, elastic-foundation model on triangle meshes):
// every box part that core hands over becomes a closed triangle mesh, its faces subdivided so
// that the foundation's springs (one per face) resolve a contact patch. Contact is penalty
// based and friction is regularized (Simbody's Stribeck law with a transition velocity vt),
// so a held object creeps at about vt·(tangential load)/(μ·normal load) instead of sticking:
// the physics tests state that creep for engines without the "stiction" capability.
//
// Mapping of the scenario's contact material to Simbody's ContactMaterial (docs/engines.md):
//   μ (per pair of roles) → static = dynamic friction, solved per role so that Simbody's
//                           harmonic-mean combination 2μ1μ2/(μ1+μ2) reproduces each pair's μ;
//   restitution e         → Hunt–Crossley dissipation c = (1 − e)/impact_speed (Simbody: e = 1 − c·v);
//   stiffness             → the elastic modulus E of a layer of thickness h (settings
//                           elastic_modulus_mpa, layer_thickness_mm): pressure = E·depth/h.
#include <Simbody.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <map>
#include <stdexcept>

#include "fingerforge/contact_reduction.hpp"
#include "fingerforge/engine_api.hpp"
#include "fingerforge/finger_coupling.hpp"
#include "fingerforge/number_text.hpp"
#include "fingerforge/plugin_api.hpp"

namespace {

using ff::BodyRole;
using ff::Pose;

struct Settings {
  double elastic_modulus = 10e6;  // Pa
  double layer_thickness = 1e-3;  // m
  double impact_speed = 0.1;      // m/s: the speed at which the restitution is met
  double transition_velocity = 0.01;  // m/s (Simbody's default)
  double accuracy = 1e-2;
  std::string integrator = "semi-explicit-euler2";
  double mesh_cell = 10e-3;  // m: largest face of a box part's contact mesh
  int max_cells = 8;       // per box edge
  double motor_band = 0.05;  // m/s: speed error at which the finger motor saturates
  double coupling_gain = 50.0;
  double coupling_stiffness = 1e3;
  double coupling_damping = 20;
  double stop_stiffness = 1e5;  // N/m: the joint-travel stops

  static std::map<std::string, std::string> defaults() {
    return {{"elastic_modulus_mpa", "10"},     {"layer_thickness_mm", "1"},      {"impact_speed_m_s", "0.1"},
            {"transition_velocity_mm_s", "10"}, {"accuracy", "1e-2"}, {"integrator", "semi-explicit-euler2"},
            {"mesh_cell_mm", "10"}, {"max_cells_per_edge", "8"},             {"motor_band_mm_s", "50"},        {"coupling_gain", "50"},
            {"coupling_stiffness_n_m", "1e3"}, {"coupling_damping_n_s_m", "20"}, {"stop_stiffness_n_m", "1e5"}};
  }
  explicit Settings(const std::map<std::string, std::string>& s) {
    for (const auto& [k, v] : s) {
      auto num = [&](double lo, double hi) { return ff::setting_number(k, v, lo, hi); };
      if (k == "elastic_modulus_mpa") elastic_modulus = num(1e-3, 1e6) * 1e6;
      else if (k == "layer_thickness_mm") layer_thickness = num(1e-3, 100) * 1e-3;
      else if (k == "impact_speed_m_s") impact_speed = num(1e-3, 100);
      else if (k == "transition_velocity_mm_s") transition_velocity = num(1e-3, 1e4) * 1e-3;
      else if (k == "accuracy") accuracy = num(1e-8, 0.1);
      else if (k == "integrator") {
        if (v != "rk-merson" && v != "rk3" && v != "semi-explicit-euler2" && v != "cpodes")
          throw std::invalid_argument("settings.integrator: '" + v +
                                      "' is not a simbody integrator; known: rk-merson, rk3, semi-explicit-euler2, cpodes");
        integrator = v;
      } else if (k == "mesh_cell_mm") mesh_cell = num(0.1, 1000) * 1e-3;
      else if (k == "max_cells_per_edge") max_cells = static_cast<int>(num(1, 1000));
      else if (k == "motor_band_mm_s") motor_band = num(1e-3, 1e4) * 1e-3;
      else if (k == "coupling_gain") coupling_gain = num(0, 1e4);
      else if (k == "coupling_stiffness_n_m") coupling_stiffness = num(0, 1e6);
      else if (k == "coupling_damping_n_s_m") coupling_damping = num(0, 1e3);
      else if (k == "stop_stiffness_n_m") stop_stiffness = num(1, 1e9);
      else throw ff::unknown_setting("simbody", k, defaults());
    }
  }
};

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

// A box as a closed triangle mesh, each face a grid of squares of at most `cell` (but at most
// max_cells_per_edge per edge, so a 1 m fixture slab stays a few hundred faces): the elastic
// foundation puts one spring at each face's centroid, so a face much larger than the contact
// patch would miss it.
SimTK::ContactGeometry::TriangleMesh box_mesh(const ff::Vec3& h, double cell, int max_cells_per_edge) {
  SimTK::Array_<SimTK::Vec3> verts;
  SimTK::Array_<int> faces;
  std::map<std::array<long, 3>, int> index;  // shared vertices along face borders keep the mesh closed
  auto vertex = [&](const ff::Vec3& p) {
    const std::array<long, 3> key{std::lround(p.x() * 1e9), std::lround(p.y() * 1e9), std::lround(p.z() * 1e9)};
    auto [it, fresh] = index.emplace(key, static_cast<int>(verts.size()));
    if (fresh) verts.push_back(to_simtk(p));
    return it->second;
  };
  int n[3];
  for (int a = 0; a < 3; ++a) n[a] = std::clamp(static_cast<int>(std::ceil(2 * h[a] / cell - 1e-9)), 1, max_cells_per_edge);
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;  // (u, v, axis) right-handed
    for (int sign : {-1, 1}) {
      for (int i = 0; i < n[u]; ++i) {
        for (int j = 0; j < n[v]; ++j) {
          auto corner = [&](int di, int dj) {
            ff::Vec3 p;
            p[axis] = sign * h[axis];
            p[u] = -h[u] + 2 * h[u] * (i + di) / n[u];
            p[v] = -h[v] + 2 * h[v] * (j + dj) / n[v];
            return vertex(p);
          };
          const int a = corner(0, 0), b = corner(1, 0), c = corner(1, 1), d = corner(0, 1);
          // counter-clockwise seen from outside: u × v = +axis
          const int tri[2][6] = {{a, b, c, a, c, d}, {a, c, b, a, d, c}};
          for (int t : tri[sign > 0 ? 0 : 1]) faces.push_back(t);
        }
      }
    }
  }
  return SimTK::ContactGeometry::TriangleMesh(verts, faces);
}

// Per-role friction values whose pairwise harmonic means are the scenario's pair coefficients:
// with x = 1/μ, x_finger + x_object = 2/μ_fo, x_object + x_fixture = 2/μ_ox, x_finger +
// x_fixture = 2/μ_other. The gripper base takes the finger's value.
struct RoleFriction {
  double finger, object, fixture;
};
RoleFriction solve_friction(const ff::ContactMaterial& m) {
  const double a = 2 / m.mu_finger_object, b = 2 / m.mu_object_fixture, c = 2 / m.mu_other;
  const double x_object = (a + b - c) / 2, x_finger = a - x_object, x_fixture = b - x_object;
  if (x_object <= 0 || x_finger <= 0 || x_fixture <= 0)
    throw std::invalid_argument("material: the friction coefficients finger–object " + std::to_string(m.mu_finger_object) +
                                ", object–fixture " + std::to_string(m.mu_object_fixture) + ", other " +
                                std::to_string(m.mu_other) +
                                " cannot be met by Simbody's per-surface coefficients (harmonic-mean combination)");
  return {1 / x_finger, 1 / x_object, 1 / x_fixture};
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

class SimbodyWorld final : public ff::World {
 public:
  SimbodyWorld(const ff::WorldDesc& d)
      : desc_(d), set_(d.settings), matter_(system_), forces_(system_), tracker_(system_), contact_(system_, tracker_) {
    system_.setUpDirection(SimTK::ZAxis);
    SimTK::Force::UniformGravity(forces_, matter_, to_simtk(d.gravity_W));
    contact_.setTransitionVelocity(set_.transition_velocity);
    const RoleFriction mu = solve_friction(d.material);
    const double dissipation = (1 - std::clamp(d.material.restitution, 0.0, 1.0)) / set_.impact_speed;
    auto material = [&](double m) { return SimTK::ContactMaterial(set_.elastic_modulus, dissipation, m, m, 0); };
    auto role_mu = [&](BodyRole r) {
      if (r == BodyRole::Object) return mu.object;
      if (r == BodyRole::Fixture) return mu.fixture;
      return mu.finger;
    };
    // Cliques: a finger never touches the base it slides on; the two fingers may touch.
    clique_left_ = SimTK::ContactSurface::createNewContactClique();
    clique_right_ = SimTK::ContactSurface::createNewContactClique();
    if (d.ground_plane) {
      // Simbody's half-space is x > 0 of its frame: turn x to −z so it fills z < ground_z
      matter_.Ground().updBody().addContactSurface(
          SimTK::Transform(SimTK::Rotation(SimTK::Pi / 2, SimTK::YAxis), SimTK::Vec3(0, 0, d.ground_z_m)),
          SimTK::ContactSurface(SimTK::ContactGeometry::HalfSpace(), material(mu.fixture)));
      surfaces_.push_back({-1, -1});
    }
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
      add_surfaces(id, bd, material(role_mu(bd.role)));
    }
    if (d.base >= 0) add_fingers(material(mu.finger));
    if (d.base >= 0) drive_ = SimTK::Force::Custom(forces_, new FingerDrive(this));

    system_.realizeTopology();
    state_ = system_.getDefaultState();
    for (std::size_t i = 0; i < d.bodies.size(); ++i) {
      const int id = static_cast<int>(i);
      if (id == d.finger_left || id == d.finger_right || mobods_[i] == SimTK::GroundIndex) continue;
      mobod(id).setQToFitTransform(state_, to_simtk(d.bodies[i].X_WB));
    }
    make_integrator();
    restart();
  }

  ~SimbodyWorld() override {
    if (std::getenv("FF_SIMBODY_STATS"))
      std::fprintf(stderr, "simbody: %d steps taken, %d attempted, %d realizations, %zu surfaces\n", integ_->getNumStepsTaken(),
                   integ_->getNumStepsAttempted(), integ_->getNumRealizations(), surfaces_.size());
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
    state_ = integ_->getState();
    for (int side = 0; side < 2; ++side) slider(side).setOneQ(state_, SimTK::MobilizerQIndex(0), q);
    restart();
  }
  void set_body_pose(int id, const Pose& X_WB) override {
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
      st.X_WB = desc_.bodies[id].X_WB;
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

  void add_surfaces(int id, const ff::BodyDesc& bd, const SimTK::ContactMaterial& mat) {
    if (!bd.geometry) return;
    SimTK::Body& body = mobods_[id] == SimTK::GroundIndex ? matter_.Ground().updBody() : mobod(id).updBody();
    // static bodies hang on Ground, so their parts sit at their world pose
    const Pose X_GB = mobods_[id] == SimTK::GroundIndex ? bd.X_WB : Pose::Identity();
    for (std::size_t k = 0; k < bd.geometry->boxes.size(); ++k) {
      const ff::BoxPart& part = bd.geometry->boxes[k];
      SimTK::ContactSurface surf(box_mesh(part.half_extents_m, set_.mesh_cell, set_.max_cells), mat, set_.layer_thickness);
      if (bd.role == BodyRole::GripperBase) surf.joinClique(clique_left_).joinClique(clique_right_);
      if (bd.role == BodyRole::FingerLeft) surf.joinClique(clique_left_);
      if (bd.role == BodyRole::FingerRight) surf.joinClique(clique_right_);
      body.addContactSurface(to_simtk(X_GB * part.X_BP), surf);
      surfaces_.push_back({id, static_cast<int>(k)});
    }
  }

  // Each finger on a slider whose axis (x of the joint frames) is its closing direction.
  void add_fingers(const SimTK::ContactMaterial& mat) {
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
      add_surfaces(id, bd, mat);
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

  // The contact patch of each touching pair of box parts, as Simbody's elastic foundation
  // resolves it (one element per mesh face inside the other part), reduced to at most
  // kPointsPerPatch points spread over it (contact_reduction.hpp); every element's force goes
  // to its nearest chosen point, so the patch's resultant force and, to within the point
  // spacing, its moment are kept. A flat finger on a flat face reports the corners of its
  // patch, as the box engines' manifolds do.
  static constexpr std::size_t kPointsPerPatch = 8;
  void read_contacts(const SimTK::State& s) {
    contacts_.clear();
    const SimTK::ContactSnapshot& snap = tracker_.getActiveContacts(s);
    const int n = contact_.getNumContactForces(s);
    for (int i = 0; i < n; ++i) {
      const SimTK::ContactForce& f = contact_.getContactForce(s, i);
      const SimTK::Contact& c = snap.getContactById(f.getContactId());
      const Surface sa = surfaces_[c.getSurface1()], sb = surfaces_[c.getSurface2()];
      contact_.calcContactPatchDetailsById(s, f.getContactId(), patch_);
      const int m = patch_.getNumDetails();
      if (m == 0) continue;
      auto detail = [&](std::size_t k) -> const SimTK::ContactDetail& { return patch_.getContactDetail(static_cast<int>(k)); };
      ff::pick_spread_points(
          static_cast<std::size_t>(m), kPointsPerPatch, [&](std::size_t k) { return detail(k).getDeformation(); },
          [&](std::size_t a, std::size_t b) { return (detail(a).getContactPoint() - detail(b).getContactPoint()).normSqr(); },
          dist_, chosen_);
      const std::size_t first = contacts_.size();
      weight_.assign(chosen_.size(), 0.0);
      for (std::size_t j = 0; j < chosen_.size(); ++j) {
        ff::Contact out;
        out.body_a = sa.body;
        out.body_b = sb.body;
        contacts_.push_back(out);
      }
      for (int k = 0; k < m; ++k) {
        const SimTK::ContactDetail& d = patch_.getContactDetail(k);
        std::size_t near = 0;
        for (std::size_t j = 1; j < chosen_.size(); ++j) {
          const auto pj = detail(chosen_[j]).getContactPoint();
          const auto pn = detail(chosen_[near]).getContactPoint();
          if ((d.getContactPoint() - pj).normSqr() < (d.getContactPoint() - pn).normSqr()) near = j;
        }
        ff::Contact& out = contacts_[first + near];
        const ff::Vec3 f_a = -from_simtk(d.getForceOnSurface2());
        const ff::Vec3 n_el = from_simtk(d.getContactNormal());
        const double w = std::abs(f_a.dot(n_el)) + 1e-12;
        out.f_a_W += f_a;
        out.p_W += w * from_simtk(d.getContactPoint());
        out.n_W = weight_[near] == 0 ? ff::Vec3(w * n_el) : ff::Vec3(out.n_W + w * n_el);
        weight_[near] += w;
        out.depth_m = std::max(out.depth_m, d.getDeformation());
      }
      for (std::size_t j = 0; j < chosen_.size(); ++j) {
        ff::Contact& out = contacts_[first + j];
        out.p_W /= weight_[j];
        out.n_W.normalize();
        if (out.n_W.dot(out.f_a_W) < 0) out.n_W = -out.n_W;  // into a from b: the way b pushes a
      }
    }
  }

  struct Surface {
    int body, part;  // body id (−1: the ground plane) and box part index
  };

  ff::WorldDesc desc_;
  Settings set_;
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  SimTK::ContactTrackerSubsystem tracker_;
  SimTK::CompliantContactSubsystem contact_;
  SimTK::Force::Custom drive_;
  SimTK::Motion::Steady base_motion_;
  SimTK::ContactCliqueId clique_left_, clique_right_;
  std::vector<SimTK::MobilizedBodyIndex> mobods_;
  SimTK::MobilizedBodyIndex slider_[2];
  std::vector<Surface> surfaces_;  // by ContactSurfaceIndex (the order surfaces were added)
  SimTK::State state_;
  std::unique_ptr<SimTK::Integrator> integ_;
  ff::Vec3 base_v_ = ff::Vec3::Zero(), base_w_ = ff::Vec3::Zero();
  double motor_speed_ = 0, motor_force_ = 0;
  std::vector<ff::Contact> contacts_;
  SimTK::ContactPatch patch_;
  std::vector<std::size_t> chosen_;  // scratch of read_contacts, kept so that a step allocates nothing
  std::vector<double> dist_, weight_;
};

void FingerDrive::calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                            SimTK::Vector& mobility_forces) const {
  world_->drive(s, mobility_forces);
}

class SimbodyEngine final : public ff::Engine {
 public:
  std::map<std::string, std::string> default_settings() const override { return Settings::defaults(); }
  std::string narrow_phase() const override { return "simbody elastic foundation (box parts as triangle meshes)"; }
  std::unique_ptr<ff::World> build(const ff::WorldDesc& d) const override {
    Settings check(d.settings);  // throws std::invalid_argument naming a bad setting
    (void)check;
    try {
      return std::make_unique<SimbodyWorld>(d);
    } catch (const SimTK::Exception::Base& e) {
      throw std::runtime_error(std::string("simbody: ") + e.what());
    }
  }
};

const char* const kCaps[] = {"box-parts", "compliant-contact", "regularized-friction", "kinematic-base", "coupled-fingers",
                             "contact-forces", nullptr};

}  // namespace

FINGERFORGE_PLUGIN(FF_PLUGIN_ENGINE, "simbody", "0.1.0",
                   "Simbody 3.7: compliant elastic-foundation contact on box-part meshes, error-controlled integration",
                   SimbodyEngine, kCaps)
