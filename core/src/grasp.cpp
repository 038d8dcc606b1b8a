// The grasp protocol. Why each phase is shaped as it is:
// - the base moves with C1 velocity ramps (a velocity step breaks implicit integrators);
// - the fingers are one coupled DOF driven by a velocity-capped motor whose force limit is the
//   grip force (a bare force slams a light finger into the object);
// - every phase ends as soon as its condition is met (rest, distance reached), so time is
//   spent only where the physics needs it.
#include "fingerforge/grasp.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <numbers>
#include <sstream>

#include "fingerforge/batch_runner.hpp"
#include "fingerforge/content_hash.hpp"
#include "fingerforge/field_contacts.hpp"
#include "fingerforge/mesh_io.hpp"
#include "fingerforge/record_io.hpp"
#include "fingerforge/sdk/error.hpp"
#include "fingerforge/meshes.hpp"
#include "fingerforge/units.hpp"

namespace ff {

const char* to_string(Outcome o) {
  switch (o) {
    case Outcome::Success: return "success";
    case Outcome::Misaligned: return "misaligned";
    case Outcome::Failure: return "failure";
  }
  return "?";
}

// The names of the protocol's phases (docs/grasp.md): placed with the fingers open, approach
// along z_T, close until the hand rests, lift, hold; then the record is classified.
const char* to_string(GraspPhase p) {
  switch (p) {
    case GraspPhase::Place: return "place";
    case GraspPhase::Approach: return "approach";
    case GraspPhase::Close: return "close";
    case GraspPhase::Lift: return "lift";
    case GraspPhase::Hold: return "hold";
  }
  return "?";
}

Pose offset_pose(const Vec3& p, const Vec3& w) {
  Pose X = Pose::Identity();
  X.linear() = rotation_from_rotvec(w);
  X.translation() = p;
  return X;
}

namespace {

// Body ids in every world the protocol builds.
constexpr int kFixture = kFixtureBody, kObject = kObjectBody, kBase = kBaseBody, kLeft = kLeftFingerBody, kRight = kRightFingerBody;

BodyDesc static_body(const std::string& name, BodyRole role, const Pose& X) {
  BodyDesc b;
  b.name = name;
  b.role = role;
  b.dynamic = false;
  b.X_WB = X;
  return b;
}

// Solid-box inertia of a finger mesh's bounding box: fingers are driven by a motor along one
// axis, so their inertia only has to be plausible, not exact.
BodyDesc finger_body(const std::string& name, BodyRole role, const TriMesh& mesh, double mass, const Pose& X) {
  BodyDesc b;
  b.name = name;
  b.role = role;
  b.mass_kg = mass;
  const MassProperties mp = mass_properties(mesh, mass);
  b.p_BBcm = mp.p_com;
  b.I_Bcm = mp.I_com;
  b.X_WB = X;
  return b;
}

// Distance along a C1 move: cosine velocity ramps of duration tr at both ends.
struct SmoothMove {
  double distance, vmax, tr, T;
  SmoothMove(double d, double v, double ramp) : distance(d), vmax(v), tr(ramp) {
    if (distance < vmax * tr) vmax = distance / tr;  // too short to reach full speed
    T = distance / vmax + tr;
  }
  double s_ramp(double t) const { return vmax / 2 * (t - tr / std::numbers::pi * std::sin(std::numbers::pi * t / tr)); }
  double at(double t) const {
    if (t <= 0) return 0;
    if (t >= T) return distance;
    if (t < tr) return s_ramp(t);
    if (t > T - tr) return distance - s_ramp(T - t);
    return vmax * tr / 2 + vmax * (t - tr);
  }
};

bool finite(const BodyState& s) {
  return s.X_WB.matrix().allFinite() && s.v_WB.allFinite() && s.w_WB.allFinite();
}

struct Failure {
  std::string reason;
};

// How a grasp ended, when a phase decides it (a failure the checks find is thrown instead).
struct Ending {
  Outcome outcome;
  std::string reason;
};

// A held grasp's outcome against the nominal grasp's final pose (its error written into the
// record). No expected pose: this is the nominal grasp itself (classified by nominal_record), or
// the nominal grasp failed and no grasp can be called aligned.
Ending classify_held(const Scenario& s, GraspRecord& rec, const std::optional<Pose>& expected, bool nominal_known) {
  if (!expected) return Ending{Outcome::Misaligned, nominal_known ? "no expected pose: the nominal grasp fails" : ""};
  // Aligned by the scenario's test: its free axes ignored (alignment_criterion.hpp)
  const AlignmentReading criterion = alignment_criterion(s.alignment);
  const AlignmentError err = criterion.error(*expected, rec.X_TO_final);
  rec.error_mm = err.mm;
  rec.error_deg = err.deg;
  return Ending{criterion.aligned(err) ? Outcome::Success : Outcome::Misaligned, ""};
}

// One grasp being simulated: the world, the clock, the record, and one function per phase. A
// phase returns an Ending when it decides the grasp, nothing when the next phase follows, and
// throws Failure for trouble the per-step checks find. The engine never decides an outcome.
class GraspRun {
 public:
  GraspRun(const GraspModel& m, const Pose& X_OT, const Pose& X_WO0, const FrameSink& sink)
      : m_(m), s_(m.scenario), P_(m.scenario.protocol), dt_(P_.time_step_s), sink_(sink), X_WO0_(X_WO0),
        wall0_(std::chrono::steady_clock::now()) {
    rec_.X_OT_grasp = X_OT;
    const Pose X_WT_grasp = X_WO0 * X_OT;
    approach_W_ = X_WT_grasp.linear().col(2);
    X_WT_start_ = X_WT_grasp;
    X_WT_start_.translation() -= approach_W_ * P_.approach_distance_m;
  }

  // 1. The world started with the gripper placed, fingers open: anything of the gripper inside the
  // object or fixture? Decided by the same fields that make the contacts, identical for every engine.
  template <class Start>
  std::optional<Ending> place(Start start) {
    w_ = &start(X_WO0_, X_WT_start_);
    // The placed world as the trajectory's first frame (no step yet, so no contacts): a grasp
    // refused right here still shows where the gripper was.
    if (sink_) record_frame(false);
    const Pose X_WG = X_WT_start_ * m_.X_TG, X_WL = X_WT_start_ * m_.X_TFl_open, X_WR = X_WT_start_ * m_.X_TFr_open;
    const std::pair<const SolidField*, Pose> parts[] = {{m_.base_field.get(), X_WG}, {m_.left_field.get(), X_WL}, {m_.right_field.get(), X_WR}};
    for (const auto& [g, X] : parts) {
      if (max_penetration(*g, X, *m_.object_field, X_WO0_) > 1e-4)
        return Ending{Outcome::Failure, std::string(reason::kCollisionInitially) + ": the open gripper intersects the object"};
      if (m_.fixture_field && max_penetration(*g, X, *m_.fixture_field, s_.fixture.X_WF) > 1e-4)
        return Ending{Outcome::Failure, std::string(reason::kCollisionInitially) + ": the open gripper intersects the fixture"};
    }
    return std::nullopt;
  }

  // 2. Approach along z_T, fingers held open.
  void approach() {
    enter(GraspPhase::Approach);
    w_->set_finger_motor(-P_.close_speed_m_s, s_.gripper.force_N);
    move_base(approach_W_, P_.approach_distance_m, P_.approach_speed_m_s);
  }

  // 3. Close and wait for rest; a hand that closed on nothing has missed.
  std::optional<Ending> close() {
    enter(GraspPhase::Close);
    w_->set_finger_motor(P_.close_speed_m_s, s_.gripper.force_N);
    const double travel = s_.gripper.stroke_m / 2;
    double q_prev[2] = {w_->finger_position(0), w_->finger_position(1)};
    const double t_close0 = t_;
    // still for kRestWindow_s: counted in steps of this scenario's time step
    constexpr double kRestWindow_s = 0.020;
    const long rest_window = std::max(1L, std::lround(kRestWindow_s / dt_));
    long rest_steps = 0;
    while (true) {
      step();
      const double q[2] = {w_->finger_position(0), w_->finger_position(1)};
      const double qd = std::max(std::abs(q[0] - q_prev[0]), std::abs(q[1] - q_prev[1])) / dt_;
      q_prev[0] = q[0];
      q_prev[1] = q[1];
      // The hand is at rest when its fingers stop (as in the reference procedure); an object
      // still settling in the fingers is judged by the lift, not by this wait.
      rest_steps = qd < P_.rest_speed_m_s ? rest_steps + 1 : 0;
      if (rest_steps >= rest_window && t_ - t_close0 > kRestWindow_s) break;
      if (t_ - t_close0 > P_.rest_timeout_s) {
        std::ostringstream os;
        os << reason::kSimulation << ": time-out, no rest within " << P_.rest_timeout_s << " s of closing";
        throw Failure{os.str()};
      }
    }
    bool touch[2] = {false, false};
    for (const Contact& c : w_->contacts()) {
      if (!pair_is(c, finger, is_object)) continue;
      const int f = finger(c.body_a) ? c.body_a : c.body_b;
      touch[f == kLeft ? 0 : 1] = true;
    }
    if (!touch[0] && !touch[1]) {
      const bool closed = w_->finger_position(0) > travel - 1e-4;
      return Ending{Outcome::Failure, std::string(reason::kMissed) + (closed ? ": fingers closed on nothing" : ": no finger touches the object")};
    }
    // The material point of the object at the TCP when the hand came to rest: how far it moves
    // in the TCP frame by the end of the hold is the slip (the reference procedure's measure).
    const Pose X_WT_closed = w_->body_state(kBase).X_WB * m_.X_TG.inverse();
    const Pose X_TO_closed = X_WT_closed.inverse() * w_->body_state(kObject).X_WB;
    p_OQ_ = X_TO_closed.inverse() * Vec3::Zero();
    return std::nullopt;
  }

  // 4. Lift straight up.
  void lift() {
    enter(GraspPhase::Lift);
    move_base(Vec3::UnitZ(), P_.lift_distance_m, P_.lift_speed_m_s);
  }

  // 5. Hold, then 6. classify: dropped, or held and judged by the scenario's alignment test
  // against the expected pose (none: this is the nominal grasp itself).
  std::optional<Ending> hold_and_classify(const std::optional<Pose>& expected, bool nominal_known) {
    enter(GraspPhase::Hold);
    // Which finger touched the object at the end of the hold is judged over the last
    // kTouchWindow_s of it, not from the last step alone: a rigid-contact solver (Bullet's
    // sequential impulses) can push a resting contact exactly out of penetration, so its points
    // vanish for a step and come back in the next (a peg held between flat fingers: 1–8 points
    // step to step). An object that really left a finger does not touch it for the whole window.
    // The contacts at hold are those of the last step in which both fingers touched.
    constexpr double kTouchWindow_s = 0.020;
    const long kTouchWindow = std::max(1L, std::lround(kTouchWindow_s / dt_));  // in this scenario's steps
    const long hold_steps = std::lround(P_.hold_s / dt_);
    long last_touch[2] = {-1, -1};
    for (long i = 0; i < hold_steps; ++i) {
      step();
      bool touch_now[2] = {false, false};
      for (const Contact& c : w_->contacts())
        if (pair_is(c, finger, is_object)) touch_now[(c.body_a == kLeft || c.body_b == kLeft) ? 0 : 1] = true;
      for (int f = 0; f < 2; ++f)
        if (touch_now[f]) last_touch[f] = i;
      if (touch_now[0] && touch_now[1]) keep_finger_contacts();
    }
    const Pose X_WO = w_->body_state(kObject).X_WB;
    const Pose X_WT = w_->body_state(kBase).X_WB * m_.X_TG.inverse();
    rec_.X_TO_final = X_WT.inverse() * X_WO;
    rec_.X_WO_final = X_WO;
    const double slip = (rec_.X_TO_final * p_OQ_).norm();
    rec_.slip_m = slip;
    bool on_fixture = false;
    for (const Contact& c : w_->contacts())
      if (pair_is(c, is_object, env)) on_fixture = true;
    const bool touch_hold[2] = {last_touch[0] >= hold_steps - kTouchWindow, last_touch[1] >= hold_steps - kTouchWindow};
    if (!touch_hold[0] || !touch_hold[1]) keep_finger_contacts();  // dropped: what touched in the last step
    if (slip > P_.drop_distance_m || on_fixture || !touch_hold[0] || !touch_hold[1]) {
      std::ostringstream os;
      os << reason::kDropped << ": ";
      if (on_fixture) os << "the object is still on the fixture";
      else if (!touch_hold[0] || !touch_hold[1]) os << "the object lost contact with the " << (touch_hold[0] ? "right" : "left") << " finger";
      else os << "the object slipped " << slip * 1e3 << " mm in the fingers (limit " << P_.drop_distance_m * 1e3 << " mm)";
      return Ending{Outcome::Failure, os.str()};
    }
    return classify_held(s_, rec_, expected, nominal_known);
  }

  GraspRecord finish(Ending e) {
    enter(phase_);  // the last phase's cost
    rec_.outcome = e.outcome;
    rec_.reason = std::move(e.reason);
    rec_.sim_time_s = t_;
    rec_.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall0_).count();
    return rec_;
  }

 private:
  static bool gripper(int b) { return b == kBase || b == kLeft || b == kRight; }
  static bool finger(int b) { return b == kLeft || b == kRight; }
  static bool env(int b) { return b == kFixture || b == -1; }
  static bool is_object(int b) { return b == kObject; }
  template <class A, class B>
  static bool pair_is(const Contact& c, A pa, B pb) {
    return (pa(c.body_a) && pb(c.body_b)) || (pa(c.body_b) && pb(c.body_a));
  }

  // The phase that ends now is charged its steps and wall time; p starts.
  void enter(GraspPhase p) {
    const auto now = std::chrono::steady_clock::now();
    PhaseCost& c = rec_.phase_cost[static_cast<int>(phase_)];
    c.steps += rec_.steps - phase_steps0_;
    c.wall_ms += std::chrono::duration<double, std::milli>(now - phase_t0_).count();
    phase_t0_ = now;
    phase_steps0_ = rec_.steps;
    phase_ = p;
  }

  // The record's contacts at hold: the finger–object contacts of the last step.
  void keep_finger_contacts() {
    rec_.contacts_at_hold.clear();
    for (const Contact& c : w_->contacts())
      if (pair_is(c, finger, is_object)) rec_.contacts_at_hold.push_back(c);
  }

  // A trajectory frame for the sink: every body's pose, and the contacts of the last step.
  void record_frame(bool with_contacts) {
    TrajectoryFrame f;
    f.t_s = t_;
    f.phase = to_string(phase_);
    for (int b = 0; b <= kRight; ++b) f.X_WB.push_back(w_->body_state(b).X_WB);
    if (with_contacts) f.contacts = w_->contacts();
    sink_(f);
  }

  // One step plus every check that turns trouble into a recorded failure.
  void step() {
    w_->step();
    t_ += dt_;
    ++rec_.steps;
    const char* const phase = to_string(phase_);
    for (int b : {kObject, kLeft, kRight}) {
      const BodyState st = w_->body_state(b);
      if (!finite(st)) throw Failure{std::string(reason::kSimulation) + ": NaN in the state of body " + std::to_string(b) + " (" + phase + ")"};
      if (st.v_WB.norm() > P_.max_speed_m_s) {
        std::ostringstream os;
        os << reason::kSimulation << ": energy blow-up, body " << b << " at " << st.v_WB.norm() << " m/s (" << phase << ")";
        throw Failure{os.str()};
      }
    }
    for (const Contact& c : w_->contacts()) {
      if (c.depth_m > P_.max_penetration_m) {
        std::ostringstream os;
        os << reason::kSimulation << ": penetration " << c.depth_m * 1e3 << " mm between bodies " << c.body_a << " and "
           << c.body_b << " (" << phase << ")";
        throw Failure{os.str()};
      }
      if (pair_is(c, gripper, env))
        throw Failure{std::string(reason::kCollision) + ": gripper touched the fixture (" + phase + ")"};
      // the prescribed (infinitely strong) base driving a finger into the object: a crash
      if (phase_ == GraspPhase::Approach && pair_is(c, gripper, is_object) && c.depth_m > 0.001)
        throw Failure{std::string(reason::kCollision) + ": gripper crashed into the object (approach)"};
    }
    if (sink_ && rec_.steps % 10 == 0) record_frame(true);
  }

  // Moves the base along a world direction with a C1 profile, stepping until it arrives.
  void move_base(const Vec3& dir_W, double distance, double speed) {
    const SmoothMove mv(distance, speed, 0.05);
    const long n = static_cast<long>(std::ceil(mv.T / dt_));
    for (long i = 0; i < n; ++i) {
      const double v = (mv.at((i + 1) * dt_) - mv.at(i * dt_)) / dt_;
      w_->set_base_velocity(dir_W * v, Vec3::Zero());
      step();
    }
    w_->set_base_velocity(Vec3::Zero(), Vec3::Zero());
  }

  const GraspModel& m_;
  const Scenario& s_;
  const ProtocolSpec& P_;
  const double dt_;
  const FrameSink& sink_;
  const Pose X_WO0_;
  const std::chrono::steady_clock::time_point wall0_;
  Vec3 approach_W_ = Vec3::Zero();
  Pose X_WT_start_ = Pose::Identity();
  Vec3 p_OQ_ = Vec3::Zero();  ///< the object's point at the TCP when the hand came to rest
  World* w_ = nullptr;  // the simulator's, for this grasp
  double t_ = 0;
  GraspPhase phase_ = GraspPhase::Place;
  std::chrono::steady_clock::time_point phase_t0_ = wall0_;  // when phase_ began
  long phase_steps0_ = 0;                                    // rec_.steps then
  GraspRecord rec_;
};

}  // namespace

GraspModel compile_model(const Scenario& s, FingerPair fingers, const TriMesh* object_mesh) {
  GraspModel m;
  m.scenario = s;
  m.object = object_mesh ? *object_mesh : load_solid(s.object.mesh, "object");
  m.object_mass = mass_properties(m.object, s.object.mass_kg);
  const FieldSettings& fs = s.contact.field;
  m.object_field = cached_solid_field(m.object, fs);
  if (s.fixture.mesh) m.fixture_field = cached_solid_field(load_solid(*s.fixture.mesh, "fixture"), fs);
  require_solid(fingers.left, "left finger");
  require_solid(fingers.right, "right finger");
  m.left_field = cached_solid_field(fingers.left, fs);
  m.right_field = cached_solid_field(fingers.right, fs);
  m.fingers = std::move(fingers);
  const double reach = std::max(-bounding_box(m.fingers.left).min.z(), -bounding_box(m.fingers.right).min.z());
  m.finger_reach_m = reach;
  const double gap_open = s.gripper.closed_gap_m + s.gripper.stroke_m;
  const double tip = s.fingers.tcp_depth_m;
  m.X_TFl_open = X_TF_open(s, Side::Left);
  m.X_TFr_open = X_TF_open(s, Side::Right);
  m.X_TG = Pose::Identity();
  m.X_TG.translation() = Vec3(0, 0, tip - reach);
  // The gripper body: a box behind the mount plane, wide enough to carry both open fingers.
  const double bx = std::max(s.gripper.base_size_m[0], gap_open + 2 * std::max(s.fingers.left.thickness_m, s.fingers.right.thickness_m));
  const Vec3 half(bx / 2, s.gripper.base_size_m[1] / 2, s.gripper.base_size_m[2] / 2);
  m.base_mesh = make_box_mesh(half, make_pose(Vec3(0, 0, -s.gripper.base_size_m[2] / 2 - 0.001), Vec3::Zero()));  // 1 mm behind the mount plane
  m.base_field = cached_solid_field(m.base_mesh, fs);
  return m;
}

GraspSimulator::GraspSimulator(const Engine& engine, std::shared_ptr<const GraspModel> model,
                               std::map<std::string, std::string> settings, WorldReuse reuse)
    : engine_(engine), model_(std::move(model)), settings_(std::move(settings)), reuse_(reuse) {}

std::vector<Pose> GraspSimulator::body_poses(const Pose& X_WO, const std::optional<Pose>& X_WT) const {
  const GraspModel& m = *model_;
  std::vector<Pose> X_WB{m.scenario.fixture.X_WF, X_WO};
  if (X_WT) {
    X_WB.push_back(*X_WT * m.X_TG);
    X_WB.push_back(*X_WT * m.X_TFl_open);
    X_WB.push_back(*X_WT * m.X_TFr_open);
  }
  return X_WB;
}

ModelDesc GraspSimulator::world_desc(const Pose& X_WO, const std::optional<Pose>& X_WT) const {
  const GraspModel& m = *model_;
  const Scenario& s = m.scenario;
  const std::vector<Pose> X_WB = body_poses(X_WO, X_WT);
  ModelDesc d;
  d.time_step_s = s.protocol.time_step_s;
  d.gravity_W = Vec3(0, 0, -units::kGravity_m_s2);
  d.material = {s.material.mu_finger_object, s.material.mu_object_fixture, s.material.mu_other, s.material.restitution};
  d.settings = settings_;
  d.bodies.push_back(static_body("fixture", BodyRole::Fixture, X_WB[kFixture]));
  BodyDesc obj;
  obj.name = "object";
  obj.role = BodyRole::Object;
  obj.mass_kg = s.object.mass_kg;
  obj.p_BBcm = m.object_mass.p_com;
  obj.I_Bcm = m.object_mass.I_com;
  obj.X_WB = X_WB[kObject];
  d.bodies.push_back(obj);
  std::vector<ContactBody> geometry{{m.fixture_field, BodyRole::Fixture, false}, {m.object_field, BodyRole::Object, true}};
  if (X_WT) {
    d.bodies.push_back(static_body("gripper-base", BodyRole::GripperBase, X_WB[kBase]));
    d.bodies.push_back(finger_body("finger-left", BodyRole::FingerLeft, m.fingers.left, s.gripper.finger_mass_kg, X_WB[kLeft]));
    d.bodies.push_back(finger_body("finger-right", BodyRole::FingerRight, m.fingers.right, s.gripper.finger_mass_kg, X_WB[kRight]));
    geometry.push_back({m.base_field, BodyRole::GripperBase, true});
    geometry.push_back({m.left_field, BodyRole::FingerLeft, true});
    geometry.push_back({m.right_field, BodyRole::FingerRight, true});
    d.base = kBase;
    d.finger_left = kLeft;
    d.finger_right = kRight;
    d.closing_axis_B = Vec3::UnitX();
    d.travel_m = s.gripper.stroke_m / 2;
  }
  // no fixture mesh: the object rests on the ground plane z = 0
  d.contact_model = make_field_contact_model(std::move(geometry), !m.fixture_field, 0.0, s.contact.points_per_pair);
  return d;
}

void GraspSimulator::compile_engine_models() const {
  std::call_once(compile_once_, [this] {
    const Scenario& s = model_->scenario;
    try {
      settle_model_ = engine_.compile(world_desc(s.object.X_WO, std::nullopt));
      // The grasp model with the TCP at the world origin: its finger poses on the base are then
      // X_TG⁻¹·X_TF exactly as the gripper defines them, whatever grasp a world is reset to.
      grasp_worlds_ = std::make_unique<WorldPool>(engine_.compile(world_desc(s.object.X_WO, Pose::Identity())),
                                                   reuse_ == WorldReuse::Pooled);
    } catch (const std::invalid_argument& e) {
      throw InputError(s.file.string() + ": engine." + std::string(e.what()));
    }
  });
}

std::size_t GraspSimulator::grasp_worlds_made() const { return grasp_worlds_ ? grasp_worlds_->worlds_made() : 0; }

Pose GraspSimulator::settled_object_pose() const {
  std::call_once(settle_once_, [this] {
    const Scenario& s = model_->scenario;
    compile_engine_models();
    const std::unique_ptr<World> w = settle_model_->make_world();
    const long n = std::lround(s.protocol.settle_s / s.protocol.time_step_s);
    for (long i = 0; i < n; ++i) w->step();
    const BodyState st = w->body_state(kObject);
    if (!finite(st)) throw RuntimeError(s.file.string() + ": the object's pose became NaN while settling on its fixture");
    const double moved = (st.X_WB.translation() - s.object.X_WO.translation()).norm();
    if (moved > 0.005) {
      std::ostringstream os;
      os << s.file.string() << ": object.pose: the object moved " << moved * 1e3
         << " mm while settling; it does not rest on its fixture at that pose (expected < 5 mm)";
      throw InputError(os.str());
    }
    X_WO_settled_ = st.X_WB;
  });
  return X_WO_settled_;
}

const GraspRecord& GraspSimulator::nominal_record() const {
  std::call_once(nominal_once_, [this] { keep_nominal(simulate(model_->scenario.X_OT_nominal, std::nullopt, {})); });
  return nominal_;
}

void GraspSimulator::keep_nominal(GraspRecord r) const {
  nominal_ = std::move(r);
  if (nominal_.held()) {
    expected_ = nominal_.X_TO_final;
    nominal_.outcome = Outcome::Success;  // by definition: it is the reference
    nominal_.error_mm = nominal_.error_deg = 0;
  }
  nominal_once_done_ = true;
}

std::optional<Pose> GraspSimulator::expected_pose() const {
  nominal_record();
  return expected_;
}

Outcome outcome_under(const GraspRecord& r, const std::optional<Pose>& X_TO_expected, const AlignmentReading& reading) {
  if (!r.held()) return Outcome::Failure;
  if (!X_TO_expected) return Outcome::Misaligned;
  return reading.aligned(*X_TO_expected, r.X_TO_final) ? Outcome::Success : Outcome::Misaligned;
}

GraspRecord GraspSimulator::run(const Pose& X_OT, const FrameSink& sink) const {
  const std::optional<Pose> expected = expected_pose();
  return simulate(X_OT, expected, sink);
}

std::vector<GraspRecord> GraspSimulator::run_batch(const std::vector<Pose>& grasps, int threads,
                                                   const std::function<void(std::size_t)>& progress) const {
  BatchRunner* runner = batch_runner();
  if (!runner && !nominal_once_done_ && !grasps.empty()) return run_batch_with_nominal(grasps, threads, progress);
  expected_pose();  // once, before the workers start
  BatchJob job;
  job.size = grasps.size();
  job.threads = threads;
  job.simulate = [&](std::size_t i) { return simulate(grasps[i], expected_, {}); };
  job.progress = progress;
  if (!runner) return run_on_threads(job);
  // Only a runner that shares the batch with other processes needs its fingerprint: the plain
  // threaded run does not hash meshes and read the scenario file again per batch.
  job.fingerprint = batch_fingerprint(grasps);
  return runner->run(job);
}

// The nominal grasp not run yet, on this process's threads: it is simulated as one more grasp of
// the batch, alongside the first of the others, instead of alone on one thread before them. A
// grasp's physics does not depend on the nominal; only its classification does, so the held
// grasps are classified once the batch is done, by the same rule (classify_held) and with the
// same result as when the nominal came first.
std::vector<GraspRecord> GraspSimulator::run_batch_with_nominal(const std::vector<Pose>& grasps, int threads,
                                                                const std::function<void(std::size_t)>& progress) const {
  std::atomic<std::size_t> done{0};
  std::mutex progress_mutex;
  BatchJob job;
  job.size = grasps.size() + 1;
  job.threads = threads;
  job.simulate = [&](std::size_t i) {
    GraspRecord r = simulate(i == 0 ? model_->scenario.X_OT_nominal : grasps[i - 1], std::nullopt, {});
    if (i > 0 && progress) {
      const std::size_t d = ++done;
      std::lock_guard lock(progress_mutex);
      progress(d);
    }
    return r;
  };
  std::vector<GraspRecord> all = run_on_threads(job);
  std::call_once(nominal_once_, [&] { keep_nominal(std::move(all[0])); });
  std::vector<GraspRecord> out(std::make_move_iterator(all.begin() + 1), std::make_move_iterator(all.end()));
  for (GraspRecord& r : out) {
    if (!r.held()) continue;
    Ending e = classify_held(model_->scenario, r, expected_, true);
    r.outcome = e.outcome;
    r.reason = std::move(e.reason);
  }
  return out;
}

std::uint64_t GraspSimulator::batch_fingerprint(const std::vector<Pose>& grasps) const {
  // What the records depend on: the model's meshes and scenario text, the engine's settings and
  // contact handling, the nominal record (the engine's own physics in one grasp) and the grasps.
  const GraspModel& m = *model_;
  std::uint64_t h = kFnvOffset;
  for (const TriMesh* mesh : {&m.object, &m.fingers.left, &m.fingers.right, &m.base_mesh}) {
    h = fnv1a_64(mesh->vertices.data(), mesh->vertices.size() * sizeof(Vec3), h);
    h = fnv1a_64(mesh->triangles.data(), mesh->triangles.size() * sizeof(mesh->triangles[0]), h);
  }
  std::error_code ec;
  if (std::filesystem::is_regular_file(m.scenario.file, ec)) h = fnv1a_64(read_file(m.scenario.file), h);
  for (const auto& [k, v] : settings_) h = fnv1a_64(k + "=" + v + "\n", h);
  h = fnv1a_64(engine_.contact_handling(), h);
  GraspRecord nominal = nominal_record();
  nominal.wall_ms = 0;  // the one field that differs between identical runs
  h = fnv1a_64(record_to_json_line(nominal), h);
  for (const Pose& X : grasps) h = fnv1a_64(X.matrix().data(), 16 * sizeof(double), h);
  return h;
}

GraspRecord GraspSimulator::simulate(const Pose& X_OT, const std::optional<Pose>& expected, const FrameSink& sink) const {
  GraspRun run(*model_, X_OT, settled_object_pose(), sink);
  std::optional<WorldPool::Lease> world;
  try {
    std::optional<Ending> end = run.place([&](const Pose& X_WO, const Pose& X_WT) -> World& {
      world.emplace(grasp_worlds_->take());
      (*world)->reset(body_poses(X_WO, X_WT));
      return **world;
    });
    if (!end) {
      run.approach();
      end = run.close();
    }
    if (!end) {
      run.lift();
      end = run.hold_and_classify(expected, nominal_once_done_);
    }
    return run.finish(*end);
  } catch (const Failure& f) {
    // The protocol's checks stopped the grasp between steps: a collision or a drop leaves an
    // ordinary state, which reset() starts over; an exploded one (NaN, a time-out) is not kept.
    if (world && f.reason.rfind(reason::kSimulation, 0) == 0) world->discard();
    return run.finish({Outcome::Failure, f.reason});
  } catch (const InputError&) {
    throw;  // a bad setting is the user's error, not the grasp's
  } catch (const std::exception& e) {
    if (world) world->discard();  // the engine may have stopped half-way through a step
    return run.finish({Outcome::Failure, std::string(reason::kSimulation) + ": engine error: " + e.what()});
  }
}

}  // namespace ff
