// The ODE engine. Contacts come from core (sdk/contact.hpp): before each step the world asks
// its ContactQuery for the manifold of every touching pair and makes each point a contact joint
// with Coulomb friction bounds (step()); with friction_patch_deg set, where a pair's points form
// a patch, the patch carries their friction as one joint and a torsion motor (plan_friction).
// A step's first solve starts from last step's friction, checked (guess_friction), which makes
// it cheaper and leaves its solution what it is.
// ODE's own collision (geoms, spaces, dCollide) is not used. The world is stepped with
// dWorldStep (the direct solver): with QuickStep the pinched object and both fingers drift
// sideways together, and QuickStep reorders constraints with ODE's global random generator,
// which would make results depend on the thread schedule.
#include <ode/ode.h>

#include <cstdarg>
#include <cstdio>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>

#include "fingerforge/sdk/engine.hpp"
#include "fingerforge/sdk/engine_settings.hpp"
#include "fingerforge/sdk/finger_coupling.hpp"
#include "fingerforge/sdk/number_text.hpp"
#include "fingerforge/sdk/plugin.hpp"

namespace {

using namespace ff;

// The settings (docs/engines.md), declared once in settings_table() below.
struct Settings {
  double erp, cfm;                  // the joints' error reduction and constraint force mixing
  double contact_erp, contact_cfm;  // the contact joints'
  double coupling_gain;             // 1/s: finger-centring feedback on the motor targets
  double coupling_stiffness;        // N/m: the rack, as a spring between the two joint positions
  double coupling_damping;          // N·s/m
  double surface_layer_m;
  double contact_tracking_m;  // ContactQuery::find_tracked's tolerance (0: found every step)
  int coulomb_solves;         // at most this many solves of a step with contacts (1: no re-solve)
  double patch_angle_rad;     // friction per patch of points whose normals lie within this (0: per point)
  bool guess_friction;        // a step's first solve starts from last step's friction (checked: guess_failed)
  bool guess_pressed;         // and a point pressed last step, its friction guessed, is pressed again (the same check)
  bool guess_passes;          // and Coulomb's further passes start from the pass before (the same check)
  bool check_guesses;         // every solve a guess found is solved again with every row bounded, and compared (tests)
  bool friction_cone;         // Coulomb's passes bound a sticking point's friction by its cone, not its box's corner
  int sleep_steps;            // a body still for this many steps sleeps (0: never; docs/engines.md, ODE)
  double sleep_speed_m_s;     // "still": slower than this
  double sleep_spin_rad_s;    // and turning slower than this
};

const std::vector<SettingSpec<Settings>>& settings_table() {
  static const std::vector<SettingSpec<Settings>> table = [] {
    std::vector<SettingSpec<Settings>> t{{"erp", "0.2", 0, 1, 1, &Settings::erp},
                                         {"cfm", "1e-10", 0, 1, 1, &Settings::cfm},
                                         {"contact_erp", "0.2", 0, 1, 1, &Settings::contact_erp},
                                         {"contact_cfm", "3e-8", 0, 1, 1, &Settings::contact_cfm},
                                         {"surface_layer_mm", "0.05", 0, 10, 1e-3, &Settings::surface_layer_m},
                                         {"coulomb_solves", "4", 1, 16, 1, &Settings::coulomb_solves},
                                         {"friction_patch_deg", "0", 0, 45, 3.14159265358979323846 / 180, &Settings::patch_angle_rad},
                                         {"guess_friction", "1", 0, 1, 1, &Settings::guess_friction},
                                         {"friction_cone", "0", 0, 1, 1, &Settings::friction_cone},
                                         {"guess_pressed", "1", 0, 1, 1, &Settings::guess_pressed},
                                         {"guess_passes", "1", 0, 1, 1, &Settings::guess_passes},
                                         {"check_guesses", "0", 0, 1, 1, &Settings::check_guesses},
                                         {"sleep_steps", "20", 0, 100000, 1, &Settings::sleep_steps},
                                         {"sleep_speed_mm_s", "0.02", 0, 1000, 1e-3, &Settings::sleep_speed_m_s},
                                         {"sleep_spin_deg_s", "0.1", 0, 1000, 3.14159265358979323846 / 180, &Settings::sleep_spin_rad_s}};
    add_shared_settings(t);
    return t;
  }();
  return table;
}

// ODE's default handlers abort the process on an error and print solver messages ("LCP
// internal error") to stderr. An error becomes an exception, which core records as a
// `failure: simulation`; messages are counted, not printed.
thread_local long g_ode_messages = 0;
[[noreturn]] void ode_error(int num, const char* msg, va_list ap) {
  char buf[512];
  std::vsnprintf(buf, sizeof buf, msg, ap);
  throw std::runtime_error("ODE error " + std::to_string(num) + ": " + buf);
}
void ode_message(int, const char*, va_list) { ++g_ode_messages; }

void ensure_ode_thread() {
  static std::once_flag once;
  std::call_once(once, [] {
    dInitODE2(0);
    dSetErrorHandler(&ode_error);
    dSetDebugHandler(&ode_error);
    dSetMessageHandler(&ode_message);
  });
  thread_local bool allocated = false;
  if (!allocated) {
    dAllocateODEDataForThread(dAllocateMaskAll);
    allocated = true;
  }
}

void to_ode(const Mat3& R, dMatrix3 out) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out[i * 4 + j] = R(i, j);
    out[i * 4 + 3] = 0;
  }
}

Mat3 from_ode(const dReal* R) {
  Mat3 M;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) M(i, j) = R[i * 4 + j];
  return M;
}

class OdeWorld;
using OdeModel = SettingsModel<Settings, OdeWorld>;  // the settings parsed once, for every world

class OdeWorld final : public World {
 public:
  explicit OdeWorld(std::shared_ptr<const OdeModel> model)
      : model_(std::move(model)), desc_(model_->desc()), set_(model_->settings()) {
    ensure_ode_thread();
    world_ = dWorldCreate();
    // Each world gets its own (single-threaded) stepping implementation: ODE's default one is
    // shared by all worlds of the process and crashes when worlds step on several threads.
    threading_ = dThreadingAllocateSelfThreadedImplementation();
    dWorldSetStepThreadingImplementation(world_, dThreadingImplementationGetFunctions(threading_), threading_);
    contact_group_ = dJointGroupCreate(0);
    dWorldSetGravity(world_, desc_.gravity_W.x(), desc_.gravity_W.y(), desc_.gravity_W.z());
    dWorldSetERP(world_, set_.erp);
    dWorldSetCFM(world_, set_.cfm);
    dWorldSetContactSurfaceLayer(world_, set_.surface_layer_m);
    dWorldSetAutoDisableFlag(world_, 0);
    bodies_.resize(desc_.bodies.size(), nullptr);
    com_.resize(desc_.bodies.size(), Vec3::Zero());
    X_WB_.resize(desc_.bodies.size(), Pose::Identity());
    for (std::size_t i = 0; i < desc_.bodies.size(); ++i) add_body(static_cast<int>(i), desc_.bodies[i]);
    reset(desc_.initial_poses());
  }
  ~OdeWorld() override {
    dJointGroupDestroy(contact_group_);
    dWorldSetStepThreadingImplementation(world_, nullptr, nullptr);
    dWorldDestroy(world_);
    dThreadingFreeImplementation(threading_);
  }

  // What a world carries from one grasp to the next is ODE's world (its settings, its step
  // memory), the bodies (mass; their state is set here in full) and this object's buffers. The
  // sliders are made again because ODE fixes a slider's reference offset from the bodies' poses
  // when it is made; the contact query is made again because it tracks contacts.
  void reset(const std::vector<Pose>& X_WB) override {
    desc_.check_poses(X_WB);
    ensure_ode_thread();  // a kept world may go on on another thread than the one that made it
    dJointGroupEmpty(contact_group_);
    for (dJointID& j : slider_)
      if (j) dJointDestroy(j), j = nullptr;
    X_W0_ = X_WB;
    // awake, still for no step yet (sleep)
    world_asleep_ = carried_asleep_ = false;
    carried_still_ = 0;
    for (std::size_t i = 0; i < asleep_.size(); ++i)
      if (asleep_[i]) dBodyEnable(bodies_[i]);
    still_.assign(bodies_.size(), 0);
    asleep_.assign(bodies_.size(), 0);
    asleep_points_.clear();
    for (std::size_t i = 0; i < bodies_.size(); ++i) {
      if (!bodies_[i]) continue;
      set_body_pose(static_cast<int>(i), X_WB[i]);
      dBodySetForce(bodies_[i], 0, 0, 0);
      dBodySetTorque(bodies_[i], 0, 0, 0);
    }
    if (desc_.base >= 0) add_gripper();
    motor_speed_ = motor_force_ = 0;
    contacts_.clear();
    last_.clear();
    query_.reset();
    if (desc_.contact_model) query_ = desc_.contact_model->make_query();
  }

  void set_base_velocity(const Vec3& v, const Vec3& w) override {
    dBodyID b = bodies_[desc_.base];
    const dReal *v0 = dBodyGetLinearVel(b), *w0 = dBodyGetAngularVel(b);
    if (Vec3(v0[0], v0[1], v0[2]) != v || Vec3(w0[0], w0[1], w0[2]) != w) world_asleep_ = false;
    // the hand carrying the world asleep goes on at a velocity that changes by rounding alone
    // (the grasp's moves are differences of positions); a real change wakes it (carry_asleep)
    if ((v - Vec3(v0[0], v0[1], v0[2])).norm() > kSameVelocity_m_s || w != Vec3::Zero()) wake_carried();
    // the base's frame origin and its COM coincide (com_ is zero for kinematic bodies)
    dBodySetLinearVel(b, v.x(), v.y(), v.z());
    dBodySetAngularVel(b, w.x(), w.y(), w.z());
  }
  void set_finger_motor(double speed, double force) override {
    if (speed != motor_speed_ || force != motor_force_) world_asleep_ = false, wake_carried();
    motor_speed_ = speed;
    motor_force_ = force;
  }
  void set_finger_position(double q) override {
    // Only valid before stepping: re-place the fingers q along their closing axes (set_body_pose wakes them).
    for (int side = 0; side < 2; ++side) {
      const int id = side == 0 ? desc_.finger_left : desc_.finger_right;
      set_body_pose(id, finger_pose_closed_by(X_W0_[id], axis_W_, side == 0, q));
    }
  }
  void set_body_pose(int id, const Pose& X_WB) override {
    dBodyID b = bodies_[id];
    if (!b) return;
    world_asleep_ = false;
    wake_carried();
    wake(id);
    const Vec3 p = X_WB * com_[id];
    dBodySetPosition(b, p.x(), p.y(), p.z());
    dMatrix3 R;
    to_ode(X_WB.linear(), R);
    dBodySetRotation(b, R);
    dBodySetLinearVel(b, 0, 0, 0);
    dBodySetAngularVel(b, 0, 0, 0);
  }

  // One step, solved again until its friction obeys Coulomb's law at every contact.
  //
  // ODE's direct solver bounds a contact's friction by μ times the normal force that contact has
  // when its friction rows enter the LCP, which is the normal force of the problem without
  // friction. Where friction itself raises the normal forces — a part wedged between slanted
  // faces, jammed in a V-groove — that bound is far too small: a peg in a 30° V-groove slid to
  // its bottom at μ = 1.5 (tan 30° = 0.58, so it must stay put), with 3 of 8 points carrying
  // friction and no normal force. So each contact's friction is given an explicit force bound
  // (ODE's constant-limit mode) of μ times its normal force: first the one of last step's
  // nearest point of the same pair (ODE's own pyramid for a new point), then, while some contact
  // is off Coulomb's law — friction above μ·N, or slipping with friction below μ·N — the step is
  // taken again from the same state with the bounds set from the normal forces just solved
  // (at most `coulomb_solves` passes, default 4; a held part needs one, a wedge closing two to
  // four; a pass is one solve, or more where a guess of its friction was wrong). With 1 every
  // contact keeps ODE's pyramid or last step's bound, unchecked: cheaper, and wrong for wedges —
  // a trade for speed studies (docs/performance.md), not the default. With `friction_patch_deg`
  // set, friction is carried per patch where a pair's points form one, per
  // point elsewhere (plan_friction).
  void step() override {
    if (world_asleep_) return;  // nothing moves: the last step's contacts and forces stand (sleep)
    collide();
    if (carried_asleep_ && carry_asleep()) return;  // carried by the hand (sleep)
    if (desc_.base >= 0) drive_fingers();
    wake_touched();
    if (points_.empty()) {
      dWorldStep(world_, desc_.time_step_s);
      remember_bounds();
      fall_asleep();
      return;
    }
    save_state();
    warm_bounds();
    plan_friction();
    guess_friction();
    int wrong_guesses = 0;  // in this pass
    for (int pass = 0;; ++pass) {
      solve();
      solved_bound_N_ = bound_N_;  // coulomb_holds sets the next solve's
      read_forces();
      dJointGroupEmpty(contact_group_);
      const bool guessed = guess_failed(wrong_guesses);
      if (!guessed && set_.check_guesses) check_guess();
      if (!guessed && (pass + 1 >= set_.coulomb_solves || coulomb_holds())) break;
      if (guessed) {
        --pass;  // the same pass again, the wrong guesses bounded
      } else {
        wrong_guesses = 0;
        guess_again();  // Coulomb's next pass, guessed from the one just solved
      }
      back_to_start();
    }
    remember_bounds();
    fall_asleep();
  }
  // One solve of the step: this step's points (and patches) as joints, then ODE's step. The
  // caller reads the forces and empties the contact group.
  void solve() {
    for (std::size_t i = 0; i < points_.size(); ++i) add_joint(points_[i], i);
    for (std::size_t k = 0; k < patches_.size(); ++k) add_patch_joints(k);
    dWorldStep(world_, desc_.time_step_s);
  }
  // Back to the state the step began in, its motor commands applied again, for another solve.
  void back_to_start() {
    restore_state();
    if (desc_.base >= 0) drive_fingers();
  }
  BodyState body_state(int id) const override {
    BodyState s;
    dBodyID b = bodies_[id];
    if (!b) {
      s.X_WB = X_W0_[id];
      return s;
    }
    const dReal* p = dBodyGetPosition(b);
    const dReal* v = dBodyGetLinearVel(b);
    const dReal* w = dBodyGetAngularVel(b);
    const Mat3 R = from_ode(dBodyGetRotation(b));
    s.X_WB.linear() = R;
    s.X_WB.translation() = Vec3(p[0], p[1], p[2]) - R * com_[id];
    s.w_WB = Vec3(w[0], w[1], w[2]);
    s.v_WB = Vec3(v[0], v[1], v[2]) + s.w_WB.cross(s.X_WB.translation() - Vec3(p[0], p[1], p[2]));
    return s;
  }
  double finger_position(int side) const override {
    return dJointGetSliderPosition(side == 0 ? slider_[0] : slider_[1]) + q0_[side];
  }
  const std::vector<Contact>& contacts() const override { return contacts_; }

 private:
  void add_body(int id, const BodyDesc& bd) {
    dBodyID body = nullptr;
    if (bd.dynamic) {
      body = dBodyCreate(world_);
      dMass m;
      dMassSetZero(&m);
      const Mat3& I = bd.I_Bcm;
      dMassSetParameters(&m, bd.mass_kg, 0, 0, 0, I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2));
      dBodySetMass(body, &m);
      com_[id] = bd.p_BBcm;
    } else if (bd.role == BodyRole::GripperBase) {
      body = dBodyCreate(world_);
      dBodySetKinematic(body);
    }
    bodies_[id] = body;
    if (body) set_body_pose(id, bd.X_WB);
  }

  void add_gripper() {
    const Pose& X_WG = X_W0_[desc_.base];
    axis_W_ = X_WG.linear() * desc_.closing_axis_B.normalized();
    for (int side = 0; side < 2; ++side) {
      const int id = side == 0 ? desc_.finger_left : desc_.finger_right;
      dJointID j = dJointCreateSlider(world_, nullptr);
      dJointAttach(j, bodies_[id], bodies_[desc_.base]);
      const Vec3 axis = side == 0 ? axis_W_ : Vec3(-axis_W_);
      dJointSetSliderAxis(j, axis.x(), axis.y(), axis.z());
      dJointSetSliderParam(j, dParamLoStop, 0.0);
      dJointSetSliderParam(j, dParamHiStop, desc_.travel_m);
      slider_[side] = j;
    }
  }

  void drive_fingers() {
    // The rack (fingerforge/sdk/finger_coupling.hpp); its force pushes the leading finger back and
    // the lagging one on, with the base taking the reaction.
    const RackDrive r = rack_drive(motor_speed_, set_.coupling_gain, set_.coupling_stiffness, set_.coupling_damping,
                                   finger_position(0), finger_position(1), dJointGetSliderPositionRate(slider_[0]),
                                   dJointGetSliderPositionRate(slider_[1]));
    dJointSetSliderParam(slider_[0], dParamVel, r.v_left);
    dJointSetSliderParam(slider_[0], dParamFMax, motor_force_);
    dJointSetSliderParam(slider_[1], dParamVel, r.v_right);
    dJointSetSliderParam(slider_[1], dParamFMax, motor_force_);
    const Vec3 f = axis_W_ * r.force_N;
    dBodyAddForce(bodies_[desc_.finger_left], f.x(), f.y(), f.z());
    dBodyAddForce(bodies_[desc_.finger_right], f.x(), f.y(), f.z());
  }

  // Core's manifold for the current poses; each point becomes a contact joint (none between
  // two bodies that do not move: the base touching the fixture is reported, not resolved).
  void collide() {
    contacts_.clear();
    points_.clear();
    if (!query_) return;
    for (std::size_t i = 0; i < bodies_.size(); ++i) X_WB_[i] = body_state(static_cast<int>(i)).X_WB;
    query_->find_tracked(X_WB_, true, set_.contact_tracking_m, points_);
    // joint feedback must keep its address through the step: sized before any joint is made
    feedback_.assign(points_.size(), dJointFeedback{});
    pressed_fb_.assign(3 * points_.size(), dJointFeedback{});
    reversed_.assign(points_.size(), false);
    jointed_.assign(points_.size(), false);
    for (const ContactPoint& p : points_) {
      Contact c;
      c.body_a = p.body_a;
      c.body_b = p.body_b;
      c.p_W = p.p_W;
      c.n_W = p.n_W;
      c.depth_m = p.depth_m;
      contacts_.push_back(c);
    }
  }

  // Point i of this step's manifold as a contact joint; its friction bounded by bound_N_[i]
  // (ODE's own pyramid μ·N while that is negative: a point new this step).
  void add_joint(const ContactPoint& p, std::size_t i) {
    dBodyID b1 = p.body_a < 0 ? nullptr : bodies_[p.body_a], b2 = p.body_b < 0 ? nullptr : bodies_[p.body_b];
    // a body asleep takes no joint: its only contacts are with bodies that do not move (wake_touched)
    const bool dyn1 = b1 && !dBodyIsKinematic(b1) && !asleep(p.body_a), dyn2 = b2 && !dBodyIsKinematic(b2) && !asleep(p.body_b);
    if (!dyn1 && !dyn2) return;
    jointed_[i] = true;
    if (pressed_[i]) {
      add_pressed_rows(p, i, b1, b2);
      apply_fixed_friction(i, dyn1 ? b1 : nullptr, dyn2 ? b2 : nullptr);
      return;
    }
    dContact ct{};
    for (int a = 0; a < 3; ++a) {
      ct.geom.pos[a] = p.p_W[a];
      ct.geom.normal[a] = p.n_W[a];  // ODE: the normal points into body 1 from body 2, as ours
    }
    ct.geom.depth = p.depth_m;
    const bool pyramid = role_[i] == kOwn && bound_N_[i] < 0;
    ct.surface.mode = (pyramid ? dContactApprox1 : 0) | dContactSoftERP | dContactSoftCFM;
    if (desc_.material.restitution > 0) {
      ct.surface.mode |= dContactBounce;
      ct.surface.bounce = desc_.material.restitution;
      ct.surface.bounce_vel = 0.01;
    }
    ct.surface.mu = pyramid ? desc_.mu_between(p.body_a, p.body_b) : bound_N_[i];  // a coefficient, or a force limit (N)
    if (guess_[i][0] != kBounded || guess_[i][1] != kBounded) {  // only points with a bound and friction of their own
      // guess_friction's: per axis a row without bounds (μ = ∞), no row (its force applied), or
      // a bounded one; dContactMu2 (in ODE 0.16 the same flag as dContactAxisDep) gives each
      // axis its own rows (a first axis without friction, μ = 0 < μ2, leaves the second its row)
      ct.surface.mode |= dContactMu2;
      auto limit = [&](int k) { return guess_[i][k] == kFree ? dInfinity : guess_[i][k] == kBounded ? bound_N_[i] : 0.0; };
      ct.surface.mu = limit(0);
      ct.surface.mu2 = limit(1);
      apply_fixed_friction(i, dyn1 ? b1 : nullptr, dyn2 ? b2 : nullptr);
    }
    if (role_[i] == kNoFriction) ct.surface.mu = 0;  // ODE makes it a single (normal) row
    if (role_[i] == kOwn) {  // the friction box's first axis (aim_point)
      for (int a = 0; a < 3; ++a) ct.fdir1[a] = dir1_[i][a];
      ct.surface.mode |= dContactFDir1;
    }
    ct.surface.soft_erp = set_.contact_erp;
    ct.surface.soft_cfm = set_.contact_cfm;
    dJointID j = dJointCreateContact(world_, contact_group_, &ct);
    dJointAttach(j, b1, b2);
    dJointSetFeedback(j, &feedback_[i]);
    // ODE swaps the bodies of a joint whose first body is the world: f1 is then b's force
    reversed_[i] = b1 == nullptr;
  }

  // A point guessed pressed (guess_pressed): its normal and its free friction axes as rows
  // without bounds, each one of ODE's distance joints (dJointCreateDBall: one row, no bounds)
  // between the point on body a and a point kLever_m behind it on b along the row's direction.
  // Its Jacobian is the contact joint's row at the point (the lever lies along the direction, so
  // its moment about b's centre has no component along it); the normal row gets the contact
  // joint's right-hand side (ERP times the depth below the surface layer) and CFM, a friction row
  // none and the world's CFM, as in ODE's contact joint. ODE's direct solver factors such rows in
  // one go, where a contact joint's normal row (force ≥ 0) is taken one at a time.
  static constexpr double kLever_m = 0.1;
  // Row r of pressed point i (0: the normal, 1 and 2: its friction axes) is one of its joints;
  // a fixed friction axis has none (its force is applied).
  bool has_pressed_row(std::size_t i, int r) const { return r == 0 || guess_[i][r - 1] == kFree; }
  void add_pressed_rows(const ContactPoint& p, std::size_t i, dBodyID b1, dBodyID b2) {
    // a joint's first body must be one: with a the world, the rows are b's, directions reversed
    const bool swap = b1 == nullptr;
    dBodyID first = swap ? b2 : b1, second = swap ? nullptr : b2;
    const double sign = swap ? -1.0 : 1.0;
    const double depth = std::max(0.0, p.depth_m - set_.surface_layer_m);
    for (int r = 0; r < 3; ++r) {
      if (!has_pressed_row(i, r)) continue;
      const Vec3 d = sign * (r == 0 ? p.n_W : axis(i, r - 1));
      const Vec3 behind = p.p_W - kLever_m * d;
      dJointID j = dJointCreateDBall(world_, contact_group_);
      dJointAttach(j, first, second);
      dJointSetDBallAnchor1(j, p.p_W.x(), p.p_W.y(), p.p_W.z());
      dJointSetDBallAnchor2(j, behind.x(), behind.y(), behind.z());
      dJointSetDBallDistance(j, kLever_m + (r == 0 ? depth : 0.0));
      dJointSetDBallParam(j, dParamERP, r == 0 ? set_.contact_erp : 0.0);
      dJointSetDBallParam(j, dParamCFM, r == 0 ? set_.contact_cfm : set_.cfm);
      dJointSetFeedback(j, &pressed_fb_[3 * i + static_cast<std::size_t>(r)]);
    }
    reversed_[i] = swap;
  }
  Vec3 pressed_force_on_first(std::size_t i) const {
    Vec3 f = Vec3::Zero();
    for (int r = 0; r < 3; ++r) {
      if (!has_pressed_row(i, r)) continue;
      const dJointFeedback& fb = pressed_fb_[3 * i + static_cast<std::size_t>(r)];
      f += Vec3(fb.f1[0], fb.f1[1], fb.f1[2]);
    }
    return f;
  }

  void read_forces() {
    raw_fn_.assign(contacts_.size(), 0.0);
    for (std::size_t i = 0; i < contacts_.size() && i < feedback_.size(); ++i) {
      const Vec3 f1 = !jointed_[i] ? Vec3(Vec3::Zero())
                      : pressed_[i] ? pressed_force_on_first(i)
                                    : Vec3(feedback_[i].f1[0], feedback_[i].f1[1], feedback_[i].f1[2]);
      contacts_[i].f_a_W = (reversed_[i] ? -1.0 : 1.0) * f1;
      if (!jointed_[i])
        if (const AsleepPoint* q = asleep_point(points_[i])) contacts_[i].f_a_W = q->f_a_W;  // as when it fell asleep
      raw_fn_[i] = contacts_[i].f_a_W.dot(points_[i].n_W);
      if (jointed_[i]) contacts_[i].f_a_W += fixed_friction(i);  // across the normal: raw_fn_ is the same
    }
    read_patch_forces();
  }

  // Coulomb's law at every contact of the step just solved: no friction above μ·N, and a point
  // that slips (relative tangential speed above kSlip_m_s) has friction at μ·N. Within
  // kTol·μ·N + kTolAbs_N; otherwise the bounds become μ times the normal forces just solved.
  // (The normal forces move with the bounds, so this fixed point is approached, not reached: at
  // 2 % an eighth of a bracket grasp's steps used all four solves, at 10 % one in sixteen, and
  // the wedged peg's error was a bound at 40 % of μN.) ODE bounds each of a contact's two
  // friction directions alone, a pyramid. Its first axis follows the point's slip (aim_point), so
  // a slipping point's friction is μ·N against its slip as Coulomb's law says; with fixed axes a
  // point slipping across both got up to √2 μN, and a ring contact spinning in the fingers 4/π of
  // its torsion (ContactPhysics.TorsionalFriction…). A sticking point keeps its axes, so where
  // it holds the box's corners allow up to √2 μN diagonally (a peg on a groove's rim at
  // tan 23.6° = 0.44 > μ 0.4 stayed put, its points' friction at 0.57 of their normal force).
  // With `friction_cone` such a point is off Coulomb's law too, and its next pass shrinks its
  // box so that a friction in that direction is bounded at μN: the rim peg then slides in, at
  // 1.4–2.4× the time (docs/engines.md), which is why it is not the default.
  static constexpr double kTol = 0.1, kTolAbs_N = 1e-3, kSlip_m_s = 1e-4;
  static constexpr double kTolArm_m = 1e-3;  // the torsion's absolute tolerance: kTolAbs_N at 1 mm
  bool coulomb_holds() {
    bool holds = true;
    for (std::size_t k = 0; k < patches_.size(); ++k)
      if (!patch_holds(k)) holds = false;
    for (std::size_t i = 0; i < points_.size(); ++i) {
      if (!jointed_[i]) continue;
      if (role_[i] != kOwn) continue;  // patch_holds
      const ContactPoint& p = points_[i];
      const Vec3 f = contacts_[i].f_a_W;
      const double cap = desc_.mu_between(p.body_a, p.body_b) * std::max(0.0, raw_fn_[i]);
      // the friction's load: its larger box component, or with `friction_cone` its magnitude
      const double box = friction_box_load(f, dir1_[i], p.n_W), ft = set_.friction_cone ? (f - f.dot(p.n_W) * p.n_W).norm() : box;
      const double slack = kTol * cap + kTolAbs_N;
      const Vec3 v = slip_velocity(p);
      const bool slips = v.norm() > kSlip_m_s;
      bool off = ft > cap + slack;
      if (!off && ft < cap - slack) off = slips;
      if (off) holds = false;
      aim_point(i, v);
      // with `friction_cone`, a sticking point held beyond μ·N in a corner of its box: the box
      // shrunk so that a friction in that direction is bounded at μ·N
      bound_N_[i] = set_.friction_cone && !slips && ft > cap + slack ? cap * box / ft : cap;
    }
    return holds;
  }
  // Body a's velocity on body b at p_W, across the normal n_W (a point's, or a patch's centre's).
  Vec3 tangential_velocity(int a, int b, const Vec3& p_W, const Vec3& n_W) const {
    const Vec3 v = point_velocity(a, p_W) - point_velocity(b, p_W);
    return v - v.dot(n_W) * n_W;
  }
  Vec3 slip_velocity(const ContactPoint& p) const { return tangential_velocity(p.body_a, p.body_b, p.p_W, p.n_W); }
  // Body a's velocity on body b at point p as the solve's rows see it: their lever arms run from
  // where the bodies' centres of mass were when the step began (saved_), not where the step
  // left them (slip_velocity's), which differ by a body's turn over the step — micrometres per
  // second on a part turning in the fingers, as much as a check of a slip's sign must not miss.
  Vec3 row_velocity(const ContactPoint& p) const {
    auto at = [&](int id) {
      if (id < 0 || !bodies_[id]) return Vec3(Vec3::Zero());
      const SavedBody& s = saved_[static_cast<std::size_t>(id)];
      return Vec3(linear_velocity(id) + angular_velocity(id).cross(p.p_W - Vec3(s.p[0], s.p[1], s.p[2])));
    };
    return at(p.body_a) - at(p.body_b);
  }
  // The larger of a friction force's components along a box's two axes (d1, n × d1).
  static double friction_box_load(const Vec3& f, const Vec3& d1, const Vec3& n) {
    return std::max(std::abs(f.dot(d1)), std::abs(f.dot(n.cross(d1))));
  }
  // A friction box's first axis for the next solve: along the slip, kept while the contact
  // sticks; across the normal n.
  static Vec3 friction_axis(const Vec3& axis, const Vec3& slip, const Vec3& n) {
    const Vec3 d = slip.norm() > kSlip_m_s ? slip : axis;
    return (d - d.dot(n) * n).normalized();
  }
  void aim_point(std::size_t i, const Vec3& slip) { dir1_[i] = friction_axis(dir1_[i], slip, points_[i].n_W); }
  Vec3 linear_velocity(int id) const {  // of its centre of mass
    dBodyID b = id < 0 ? nullptr : bodies_[id];
    if (!b) return Vec3::Zero();
    const dReal* v = dBodyGetLinearVel(b);
    return Vec3(v[0], v[1], v[2]);
  }
  Vec3 angular_velocity(int id) const {
    dBodyID b = id < 0 ? nullptr : bodies_[id];
    if (!b) return Vec3::Zero();
    const dReal* w = dBodyGetAngularVel(b);
    return Vec3(w[0], w[1], w[2]);
  }
  Vec3 point_velocity(int id, const Vec3& p_W) const {
    dBodyID b = id < 0 ? nullptr : bodies_[id];
    if (!b) return Vec3::Zero();
    dVector3 v;
    dBodyGetPointVel(b, p_W.x(), p_W.y(), p_W.z(), v);
    return Vec3(v[0], v[1], v[2]);
  }

  // Friction per patch (`friction_patch_deg`, off by default). A pair's points whose normals lie
  // within that angle of the first one's form a patch. While every point of a patch has a bound
  // from the step before (and it has three or more), its points take only their normal rows,
  // and the patch's friction is one contact joint at its centre of pressure (weighted by those
  // bounds; ODE's contact joint always has a normal row, made inert here by a huge CFM) and an
  // angular motor about its normal. Three rows per point become one, plus four per patch: a pinch
  // held on 8 points per finger has an LCP of 36 rows instead of 60, and the direct solver's
  // cost grows with the cube of the rows.
  //
  // Its friction is a soft finger's (an elliptic limit surface). With F = μ Σ N_i and
  // T = μ Σ N_i d_i (d_i: point i's distance from the centre across the normal), a patch that
  // slips with velocity v at its centre and spin ω about its normal has the friction F² |v| / D
  // against v and the torsion T² |ω| / D against ω, D = √(F² |v|² + T² ω²): maximum dissipation
  // on (f/F)² + (τ/T)² = 1, so a pure slide has F, a pure spin about the centre T, and a spin about
  // another point less of each. That is what the bounds are while it slips, the friction's first
  // axis along the slip; a patch that sticks has the box F (each axis), T (as a point's pyramid,
  // the box may hold up to √2 and both at once). The solve is checked against that, and taken
  // again with the bounds of the motion it made, as for points (patch_holds).
  static constexpr int kOwn = -1, kNoFriction = -2;
  static constexpr double kInertCfm = 1e3;
  struct Patch {
    std::size_t first, count;  // its points: members_[first, first + count)
    Vec3 p_W, n_W;             // centre of pressure, unit normal
    double F_N = 0, T_N_m = 0;  // its capacities μ Σ N_i, μ Σ N_i d_i
    Vec3 dir_W;                 // the friction's first axis (the second: n × it)
    double friction_N = 0, torsion_N_m = 0;  // the next solve's bounds
    Vec3 f_t_W = Vec3::Zero();  // solved: friction on a from b at p_W
    double tau_N_m = 0;         // solved: torsion on a from b about n_W
    bool reversed = false;      // ODE swapped its bodies (a was the world)
  };
  static Vec3 plane_axis(const Vec3& n_W) {
    dVector3 n{n_W.x(), n_W.y(), n_W.z()}, d1, d2;
    dPlaneSpace(n, d1, d2);
    return Vec3(d1[0], d1[1], d1[2]);
  }
  // The first solve's friction: each point's axes (along its slip, else the plane's), and the
  // patches with their bounds.
  void plan_friction() {
    patches_.clear();
    members_.clear();
    role_.assign(points_.size(), kOwn);
    dir1_.resize(points_.size());
    for (std::size_t i = 0; i < points_.size(); ++i) {
      dir1_[i] = plane_axis(points_[i].n_W);
      aim_point(i, slip_velocity(points_[i]));
    }
    if (set_.patch_angle_rad <= 0) return;
    const double cos_max = std::cos(set_.patch_angle_rad);
    used_.assign(points_.size(), 0);
    for (std::size_t i = 0; i < points_.size(); ++i) {
      if (used_[i]) continue;
      const ContactPoint& seed = points_[i];
      const std::size_t first = members_.size();
      bool warm = true;
      for (std::size_t j = i; j < points_.size() && points_[j].body_a == seed.body_a && points_[j].body_b == seed.body_b; ++j)
        if (!used_[j] && points_[j].n_W.dot(seed.n_W) >= cos_max) {
          used_[j] = 1;
          members_.push_back(j);
          if (bound_N_[j] < 0) warm = false;
        }
      const std::size_t count = members_.size() - first;
      if (!warm || count < 3) {  // a new point, or too few points to gain rows: friction per point
        members_.resize(first);
        continue;
      }
      Patch k;
      k.first = first;
      k.count = count;
      k.p_W = k.n_W = Vec3::Zero();
      double w_sum = 0;
      for (std::size_t m = first; m < first + count; ++m) {
        const ContactPoint& q = points_[members_[m]];
        const double w = bound_N_[members_[m]] + 1e-9;  // + ε: a patch without load is centred
        k.p_W += w * q.p_W;
        k.n_W += w * q.n_W;
        w_sum += w;
        role_[members_[m]] = kNoFriction;
      }
      k.p_W /= w_sum;
      k.n_W.normalize();
      k.dir_W = plane_axis(k.n_W);
      set_capacity(k);
      aim(k);
      patches_.push_back(k);
    }
    patch_fb_.assign(2 * patches_.size(), dJointFeedback{});
  }
  // Point j's offset from the patch's centre across its normal, and its length (the point's arm).
  Vec3 across(const Patch& k, std::size_t j) const {
    const Vec3 r = points_[j].p_W - k.p_W;
    return r - r.dot(k.n_W) * k.n_W;
  }
  double arm(const Patch& k, std::size_t j) const { return across(k, j).norm(); }
  void set_capacity(Patch& k) {
    k.F_N = k.T_N_m = 0;
    for (std::size_t m = k.first; m < k.first + k.count; ++m) {
      const std::size_t j = members_[m];
      k.F_N += bound_N_[j];
      k.T_N_m += bound_N_[j] * arm(k, j);
    }
  }
  // The next solve's axes and bounds for the patch's motion now (body a's on b at its centre:
  // tangential velocity v, spin w about the normal): the soft finger's friction of that slip,
  // or, sticking, the box of the capacities. Returns whether it slips.
  bool aim(Patch& k) {
    const ContactPoint& p = points_[members_[k.first]];
    const Vec3 v = tangential_velocity(p.body_a, p.body_b, k.p_W, k.n_W);
    const double w = (angular_velocity(p.body_a) - angular_velocity(p.body_b)).dot(k.n_W);
    const bool slips = v.norm() > kSlip_m_s || (k.F_N > 0 && std::abs(w) * k.T_N_m / k.F_N > kSlip_m_s);
    k.dir_W = friction_axis(k.dir_W, v, k.n_W);
    k.friction_N = k.F_N;
    k.torsion_N_m = k.T_N_m;
    const double D = std::sqrt(k.F_N * k.F_N * v.squaredNorm() + k.T_N_m * k.T_N_m * w * w);
    if (slips && D > 0) {
      k.friction_N = k.F_N * k.F_N * v.norm() / D;
      k.torsion_N_m = k.T_N_m * k.T_N_m * std::abs(w) / D;
    }
    return slips;
  }
  void add_patch_joints(std::size_t i) {
    Patch& k = patches_[i];
    patch_fb_[2 * i] = patch_fb_[2 * i + 1] = dJointFeedback{};
    if (!jointed_[members_[k.first]]) return;  // neither body moves (add_joint, for its points)
    const ContactPoint& p = points_[members_[k.first]];
    dBodyID b1 = p.body_a < 0 ? nullptr : bodies_[p.body_a], b2 = p.body_b < 0 ? nullptr : bodies_[p.body_b];
    k.reversed = b1 == nullptr;
    if (k.friction_N > 0) {
      dContact ct{};
      for (int a = 0; a < 3; ++a) {
        ct.geom.pos[a] = k.p_W[a];
        ct.geom.normal[a] = k.n_W[a];
        ct.fdir1[a] = k.dir_W[a];
      }
      ct.geom.depth = 0;
      ct.surface.mode = dContactSoftCFM | dContactFDir1;
      ct.surface.soft_cfm = kInertCfm;
      ct.surface.mu = k.friction_N;
      dJointID j = dJointCreateContact(world_, contact_group_, &ct);
      dJointAttach(j, b1, b2);
      dJointSetFeedback(j, &patch_fb_[2 * i]);
    }
    if (k.torsion_N_m > 0) {
      dJointID t = dJointCreateAMotor(world_, contact_group_);
      dJointAttach(t, b1, b2);
      dJointSetAMotorMode(t, dAMotorUser);
      dJointSetAMotorNumAxes(t, 1);
      dJointSetAMotorAxis(t, 0, 0, k.n_W.x(), k.n_W.y(), k.n_W.z());
      dJointSetAMotorParam(t, dParamVel, 0);
      dJointSetAMotorParam(t, dParamFMax, k.torsion_N_m);
      dJointSetFeedback(t, &patch_fb_[2 * i + 1]);
    }
  }
  // A patch's solved friction and torsion, and their share at each of its points as reported
  // (contacts()): the friction in proportion to the points' normal forces, the torsion as
  // forces across the arms in proportion to N_i r_i, so that the points' forces add up to the
  // patch's force and, about its centre, to its torsion.
  void read_patch_forces() {
    for (std::size_t i = 0; i < patches_.size(); ++i) {
      Patch& k = patches_[i];
      const double s = k.reversed ? -1.0 : 1.0;
      const dJointFeedback &ff = patch_fb_[2 * i], &ft = patch_fb_[2 * i + 1];
      const Vec3 f = s * Vec3(ff.f1[0], ff.f1[1], ff.f1[2]);
      k.f_t_W = f - f.dot(k.n_W) * k.n_W;
      k.tau_N_m = s * k.n_W.dot(Vec3(ft.t1[0], ft.t1[1], ft.t1[2]));
      double n_sum = 0, nd2_sum = 0;
      for (std::size_t m = k.first; m < k.first + k.count; ++m) {
        const std::size_t j = members_[m];
        const double fn = std::max(0.0, raw_fn_[j]), d = arm(k, j);
        n_sum += fn;
        nd2_sum += fn * d * d;
      }
      if (n_sum <= 0) continue;
      for (std::size_t m = k.first; m < k.first + k.count; ++m) {
        const std::size_t j = members_[m];
        const double fn = std::max(0.0, raw_fn_[j]);
        const Vec3 r = across(k, j);
        contacts_[j].f_a_W += fn / n_sum * k.f_t_W;
        if (nd2_sum > 0) contacts_[j].f_a_W += k.tau_N_m * fn / nd2_sum * k.n_W.cross(r);
      }
    }
  }
  // Coulomb's law for a patch, from the normal forces just solved: no friction component above
  // the bounds its motion now calls for (aim), and, slipping, friction and torsion at them.
  // Within kTol of its capacities; the next solve, if any, has those bounds.
  bool patch_holds(std::size_t i) {
    Patch& k = patches_[i];
    const ContactPoint& p = points_[members_[k.first]];
    if (!jointed_[members_[k.first]]) return true;
    const double mu = desc_.mu_between(p.body_a, p.body_b);
    for (std::size_t m = k.first; m < k.first + k.count; ++m) {
      const std::size_t j = members_[m];
      bound_N_[j] = mu * std::max(0.0, raw_fn_[j]);
    }
    set_capacity(k);
    const double load = friction_box_load(k.f_t_W, k.dir_W, k.n_W), tau = std::abs(k.tau_N_m);  // in the solve's axes
    const bool slips = aim(k);
    const double slack_f = kTol * k.F_N + kTolAbs_N, slack_t = kTol * k.T_N_m + kTolAbs_N * kTolArm_m;
    bool off = load > k.friction_N + slack_f || tau > k.torsion_N_m + slack_t;
    if (slips) off = off || std::abs(k.f_t_W.norm() - k.friction_N) > slack_f || std::abs(tau - k.torsion_N_m) > slack_t;
    return !off;
  }

  // `check_guesses` (off by default; for tests): a solve whose guesses all held is taken again
  // from the same state with every row bounded, the problem the guesses stand for, and the two
  // must end in the same state — the guess's claim, checked at every solve it makes. On the
  // physics tests' grasps they end at most 1.05e-9 m/s apart; a difference beyond kCheckTol_m_s
  // (at a lever of kCheckArm_m for spins) is an error, recorded as a `failure: simulation` of the
  // grasp. (The bracket IFM pinch, ill-conditioned, exceeds it in 1 % of its solves, up to
  // 2.7e-7 m/s: docs/engines.md.) The guessed solve's state is kept.
  static constexpr double kCheckTol_m_s = 1e-8, kCheckArm_m = 0.1;
  void check_guess() {
    bool any = false;
    for (std::size_t i = 0; i < points_.size(); ++i) {
      if (!jointed_[i]) continue;
      // ODE's pyramid (a new point's friction bounded by μ times its normal force) is no bounded
      // problem of fixed bounds: its bound is the normal force when its rows enter the solver,
      // which depends on which rows came before. A solve with such a point is not checked.
      if (role_[i] == kOwn && bound_N_[i] < 0) return;
      any |= guess_[i][0] != kBounded || guess_[i][1] != kBounded || pressed_[i];
    }
    if (!any) return;
    std::vector<SavedBody> guessed(bodies_.size());
    save_state_into(guessed);
    const auto guess = guess_;
    const auto pressed = pressed_;
    back_to_start();
    clear_guesses();
    solve();
    dJointGroupEmpty(contact_group_);
    double worst = 0;
    for (std::size_t i = 0; i < bodies_.size(); ++i) {
      if (!bodies_[i]) continue;
      const dReal *v = dBodyGetLinearVel(bodies_[i]), *w = dBodyGetAngularVel(bodies_[i]);
      for (int a = 0; a < 3; ++a)
        worst = std::max({worst, std::abs(v[a] - guessed[i].v[a]), kCheckArm_m * std::abs(w[a] - guessed[i].w[a])});
    }
    restore_state_from(guessed);
    guess_ = guess;
    pressed_ = pressed;
    if (worst > kCheckTol_m_s) {
      char msg[160];
      std::snprintf(msg, sizeof msg, "ODE: a guessed solve is not its bounded problem's solution (check_guesses): velocities %.3g m/s apart", worst);
      throw std::runtime_error(msg);
    }
  }
  // The bodies' state before a step, to take it again.
  struct SavedBody {
    dVector3 p, v, w;
    dQuaternion q;
  };
  void save_state() { save_state_into(saved_); }
  void restore_state() { restore_state_from(saved_); }
  void save_state_into(std::vector<SavedBody>& saved) const {
    saved.resize(bodies_.size());
    for (std::size_t i = 0; i < bodies_.size(); ++i) {
      dBodyID b = bodies_[i];
      if (!b) continue;
      SavedBody& s = saved[i];
      const dReal *p = dBodyGetPosition(b), *v = dBodyGetLinearVel(b), *w = dBodyGetAngularVel(b), *q = dBodyGetQuaternion(b);
      for (int a = 0; a < 3; ++a) {
        s.p[a] = p[a];
        s.v[a] = v[a];
        s.w[a] = w[a];
      }
      for (int a = 0; a < 4; ++a) s.q[a] = q[a];
    }
  }
  void restore_state_from(const std::vector<SavedBody>& saved) {
    for (std::size_t i = 0; i < bodies_.size(); ++i) {
      dBodyID b = bodies_[i];
      if (!b) continue;
      const SavedBody& s = saved[i];
      dBodySetPosition(b, s.p[0], s.p[1], s.p[2]);
      dBodySetQuaternion(b, s.q);
      dBodySetLinearVel(b, s.v[0], s.v[1], s.v[2]);
      dBodySetAngularVel(b, s.w[0], s.w[1], s.w[2]);
    }
  }

  // A point of the step just solved, for the next one (last_).
  struct Remembered {
    int a, b;
    Vec3 p_A;
    double fn_N;
    Vec3 f_t_W;      // its friction on a
    double bound_N;  // its friction's bound (< 0: ODE's pyramid, or a patch's)
  };
  // Each point's first friction bound: μ times the normal force of last step's nearest point of
  // the same pair (within kMatch_m, in body a's frame), or ODE's pyramid for a new point.
  static constexpr double kMatch_m = 0.0003;
  void warm_bounds() {
    bound_N_.assign(points_.size(), -1.0);
    match_.assign(points_.size(), -1);
    for (std::size_t i = 0; i < points_.size(); ++i) {
      const ContactPoint& p = points_[i];
      const Vec3 p_A = point_in_a(p);
      double best = kMatch_m * kMatch_m;
      for (std::size_t m = 0; m < last_.size(); ++m) {
        const Remembered& r = last_[m];
        if (r.a == p.body_a && r.b == p.body_b && (r.p_A - p_A).squaredNorm() < best) {
          best = (r.p_A - p_A).squaredNorm();
          bound_N_[i] = desc_.mu_between(p.body_a, p.body_b) * r.fn_N;
          match_[i] = static_cast<int>(m);
        }
      }
    }
  }
  // The guess that speeds up the first solve (`guess_friction`, on by default). ODE's direct
  // solver factors the rows without bounds in one go and takes the bounded ones one at a time,
  // each with updates of the factorization and often pivots (ODE 0.16 lcp.cpp), so a held
  // part's LCP is mostly its friction rows taken one by one. Each friction axis of a point
  // matched to last step's is guessed from how last step's friction lay on it: inside its bound
  // (kFree: a row without bounds, μ = ∞, one of the rows factored at once), at its bound (kAtPlus,
  // kAtMinus: no row; the bound's force is applied to both bodies), or in between (kBounded). The
  // solve is then checked against the bounded problem's conditions: a free axis's friction within
  // its bound, and a fixed axis's point not slipping along its friction (friction opposes
  // slip). Where all hold, the solution is the bounded problem's own: that problem's solution is
  // unique (every row has a CFM, so its matrix is positive definite) and this one meets all its
  // conditions. Otherwise the axes that failed are bounded and the solve is taken again (after
  // kMaxWrongGuesses wrong guesses in a pass, with every axis bounded). Coulomb's further passes
  // are guessed the same way from the pass before (guess_again).
  static constexpr signed char kBounded = 0, kFree = 1, kAtPlus = 2, kAtMinus = 3;
  static constexpr double kInside = 0.8, kAtBound = 0.999;  // of last step's bound
  Vec3 axis(std::size_t i, int k) const { return k == 0 ? dir1_[i] : Vec3(points_[i].n_W.cross(dir1_[i])); }
  void guess_friction() {
    clear_guesses();
    if (!set_.guess_friction) return;
    for (std::size_t i = 0; i < points_.size(); ++i) {
      if (match_[i] < 0 || role_[i] != kOwn || !(bound_N_[i] > 0)) continue;
      guess_point(i, last_[match_[i]]);
    }
  }
  // The same guess for Coulomb's next pass (its bounds just set by coulomb_holds), from the
  // pass just solved: each point's friction as it came out of it, against the bound it was
  // solved with. The pass is checked as the first one is (guess_failed), so what it ends with is
  // its bounded problem's solution, as when every axis was bounded; it costs a first solve's
  // factorization instead of every friction row taken one at a time (docs/performance.md).
  void guess_again() {
    clear_guesses();
    if (!set_.guess_friction || !set_.guess_passes) return;
    for (std::size_t i = 0; i < points_.size(); ++i)
      if (jointed_[i] && role_[i] == kOwn && bound_N_[i] > 0) guess_point(i, remembered(i));
  }
  // Point i's guess from a solve r of it (its friction, the bound it was solved with, its normal
  // force): none where that solve had no bound of its own (ODE's pyramid, or a patch's).
  void guess_point(std::size_t i, const Remembered& r) {
    if (!(r.bound_N > 0)) return;
    for (int k = 0; k < 2; ++k) {
      const double c = r.f_t_W.dot(axis(i, k));
      if (std::abs(c) >= kAtBound * r.bound_N)
        guess_[i][k] = c > 0 ? kAtPlus : kAtMinus;
      else if (std::abs(c) < kInside * r.bound_N)
        guess_[i][k] = kFree;
    }
    // pressed, with both friction axes guessed: pressed again (add_pressed_rows), checked as the
    // friction is (its normal force not negative). Not with restitution, whose bounce the
    // contact joint's row carries.
    pressed_[i] = set_.guess_pressed && desc_.material.restitution <= 0 && r.fn_N > kPressed_N && guess_[i][0] != kBounded &&
                  guess_[i][1] != kBounded;
  }
  static constexpr double kPressed_N = 1e-3;
  static constexpr int kMaxWrongGuesses = 2;  // wrong guesses in a pass, after which every axis of it is bounded
  void clear_guesses() {
    guess_.assign(points_.size(), {kBounded, kBounded});
    pressed_.assign(points_.size(), 0);
  }
  // A fixed axis's friction, as the sign of its bound along the axis (0: the axis has a row).
  static double fixed_sign(signed char g) { return g == kAtPlus ? 1.0 : g == kAtMinus ? -1.0 : 0.0; }
  // A fixed axis's friction, on body a (the bound along the axis, its sign guessed).
  Vec3 fixed_friction(std::size_t i) const {
    Vec3 f = Vec3::Zero();
    for (int k = 0; k < 2; ++k)
      if (const double sign = fixed_sign(guess_[i][k]); sign != 0) f += sign * bound_N_[i] * axis(i, k);
    return f;
  }
  void apply_fixed_friction(std::size_t i, dBodyID a, dBodyID b) {
    const Vec3 f = fixed_friction(i), &p = points_[i].p_W;
    if (f.squaredNorm() == 0) return;
    if (a) dBodyAddForceAtPos(a, f.x(), f.y(), f.z(), p.x(), p.y(), p.z());
    if (b) dBodyAddForceAtPos(b, -f.x(), -f.y(), -f.z(), p.x(), p.y(), p.z());
  }
  // Whether the pass just solved must be taken again; wrong_guesses: the pass's count so far.
  bool guess_failed(int& wrong_guesses) {
    bool failed = false;
    for (std::size_t i = 0; i < points_.size(); ++i) {
      if (!jointed_[i]) continue;
      for (int k = 0; k < 2; ++k) {
        const signed char g = guess_[i][k];
        if (g == kBounded) continue;
        const Vec3 d = axis(i, k);
        const bool holds = g == kFree ? std::abs(contacts_[i].f_a_W.dot(d)) <= bound_N_[i]
                                      : fixed_sign(g) * row_velocity(points_[i]).dot(d) <= 0;
        if (holds) continue;
        guess_[i][k] = kBounded;
        pressed_[i] = 0;
        failed = true;
      }
      // a row without bounds may pull: then the point is a contact joint again
      if (pressed_[i] && raw_fn_[i] < 0) {
        pressed_[i] = 0;
        failed = true;
      }
    }
    if (failed && ++wrong_guesses >= kMaxWrongGuesses) clear_guesses();
    return failed;
  }
  // A point of this step's manifold in the frame of its body a (the world for the ground plane),
  // at the poses the manifold was found for: where last step's points are matched.
  Vec3 point_in_a(const ContactPoint& p) const { return p.body_a < 0 ? p.p_W : Vec3(X_WB_[p.body_a].inverse() * p.p_W); }
  void remember_bounds() {
    last_.clear();
    for (std::size_t i = 0; i < points_.size(); ++i) {
      if (jointed_[i]) last_.push_back(remembered(i));
      else if (const AsleepPoint* q = asleep_point(points_[i])) last_.push_back(q->r);  // for the step it wakes in
    }
  }
  // Point i of the step just solved, as the next step's warm start.
  Remembered remembered(std::size_t i) const {
    const ContactPoint& p = points_[i];
    const Vec3 p_A = point_in_a(p), f = contacts_[i].f_a_W;
    // the friction and the bound it was solved with: the next step's guess (guess_friction)
    const double bound = role_[i] == kOwn ? solved_bound_N_[i] : -1.0;
    return {p.body_a, p.body_b, p_A, std::max(0.0, raw_fn_[i]), f - f.dot(p.n_W) * p.n_W, bound};
  }

  // Sleep (`sleep_steps`, `sleep_speed_mm_s`, `sleep_spin_deg_s`): a body that has stayed still
  // does not need its contacts solved again; what ODE would do with it is keep it where it is.
  // - A body without joints (the part) that has been still for sleep_steps steps, and whose
  //   contacts are all with bodies that do not move (the fixture, the ground, a body asleep),
  //   falls asleep: ODE disables it, its velocity is set to zero, its contacts keep the forces of
  //   the step it fell asleep in (reported, and the warm start of the step it wakes in). It wakes
  //   when a contact pairs it with a body that is awake — a finger, the gripper, another part.
  //   So the part resting in its fixture during the approach costs nothing until a finger comes.
  // - The whole world, when the base is still and every dynamic body has been still for
  //   sleep_steps steps (a part held in the closed fingers after the lift): a step is then
  //   nothing at all, the last contacts and forces stand, until a command changes (the base's
  //   velocity, the finger motor, a pose set). A part that slips or turns in the fingers is not
  //   still and never sleeps; one creeping below the thresholds (0.02 mm/s, 0.1°/s by default)
  //   is held where it is — at most 0.01 mm and 0.05° over the protocol's 0.5 s hold.
  // - The whole world while the hand moves at one velocity, every body still relative to it and
  //   touching nothing that does not move: carried along unsolved (fall_asleep_carried below).
  bool asleep(int id) const { return id >= 0 && static_cast<std::size_t>(id) < asleep_.size() && asleep_[static_cast<std::size_t>(id)]; }
  void wake(int id) {
    if (!asleep(id)) return;
    asleep_[static_cast<std::size_t>(id)] = 0;
    still_[static_cast<std::size_t>(id)] = 0;
    dBodyEnable(bodies_[id]);
    std::erase_if(asleep_points_, [id](const AsleepPoint& q) { return q.a == id || q.b == id; });
  }
  bool dynamic(std::size_t i) const { return bodies_[i] && !dBodyIsKinematic(bodies_[i]); }
  // Body id can move: a dynamic one awake, or the kinematic gripper (not the ground, a static body
  // or a body asleep).
  bool moves(int id) const { return id >= 0 && bodies_[id] && !asleep(id); }
  // Before this step's joints are made: a body asleep that a body that moves now touches wakes,
  // and so on through bodies asleep that touch it.
  void wake_touched() {
    for (bool woke = true; woke;) {
      woke = false;
      for (const ContactPoint& p : points_) {
        const int sleeper = asleep(p.body_a) ? p.body_a : asleep(p.body_b) ? p.body_b : -1;
        if (sleeper < 0 || !moves(sleeper == p.body_a ? p.body_b : p.body_a)) continue;
        wake(sleeper);
        woke = true;
      }
    }
  }

  // After a step: count each body's still steps, then put to sleep what may sleep.
  void fall_asleep() {
    if (set_.sleep_steps <= 0) return;
    const auto N = static_cast<unsigned>(set_.sleep_steps);
    bool all_still = true;
    for (std::size_t i = 0; i < bodies_.size(); ++i) {
      if (!dynamic(i) || asleep_[i]) continue;
      still_[i] = still_at(i, Vec3::Zero()) ? still_[i] + 1 : 0;
      if (still_[i] < N) all_still = false;
    }
    if (desc_.base >= 0 && (linear_velocity(desc_.base) != Vec3::Zero() || hand_turns())) all_still = false;
    if (all_still) {
      world_asleep_ = true;
      return;
    }
    for (std::size_t i = 0; i < bodies_.size(); ++i) {
      const int id = static_cast<int>(i);
      if (!dynamic(i) || asleep_[i] || still_[i] < N || dBodyGetNumJoints(bodies_[i]) > 0) continue;  // contact joints are gone by now
      bool alone = true;
      for (const ContactPoint& p : points_)
        if ((p.body_a == id && moves(p.body_b)) || (p.body_b == id && moves(p.body_a))) alone = false;
      if (!alone) continue;
      for (std::size_t k = 0; k < points_.size(); ++k)
        if (points_[k].body_a == id || points_[k].body_b == id)
          asleep_points_.push_back({points_[k].body_a, points_[k].body_b, points_[k].feature, contacts_[k].f_a_W, remembered(k)});
      asleep_[i] = 1;
      dBodyDisable(bodies_[i]);
      dBodySetLinearVel(bodies_[i], 0, 0, 0);
      dBodySetAngularVel(bodies_[i], 0, 0, 0);
    }
    fall_asleep_carried();
  }

  // Sleep while the hand moves (docs/engines.md, ODE): a world whose hand has gone on at one
  // velocity without turning for sleep_steps steps, every body awake still relative to it all
  // that time, and none of them touching a body that does not move (the fixture, the ground, a
  // body asleep), is the world at rest seen from a frame that moves at that velocity: Galilean
  // invariance says its next state is this one carried along, with the same forces. So such
  // a world is not solved again: every body that moves goes on at the hand's velocity
  // (carry_asleep) until a command changes, or a body that moves touches one that does not.
  static constexpr double kSameVelocity_m_s = 1e-9;  // a change of the hand's velocity below this is rounding
  void fall_asleep_carried() {
    if (desc_.base < 0) return;
    const Vec3 v_B = linear_velocity(desc_.base);
    if (v_B == Vec3::Zero() || hand_turns()) {
      carried_still_ = 0;
      return;
    }
    bool still = true;
    for (std::size_t i = 0; i < bodies_.size() && still; ++i)
      if (dynamic(i) && !asleep_[i]) still = still_at(i, v_B);
    for (std::size_t k = 0; k < points_.size() && still; ++k) still = !touches_still(points_[k]);
    carried_still_ = still ? carried_still_ + 1 : 0;
    if (carried_still_ < static_cast<unsigned>(set_.sleep_steps)) return;
    carried_asleep_ = true;
    carried_points_.clear();
    for (std::size_t k = 0; k < points_.size(); ++k)
      carried_points_.push_back({points_[k].body_a, points_[k].body_b, points_[k].feature, contacts_[k].f_a_W, remembered(k)});
    for (std::size_t i = 0; i < bodies_.size(); ++i) {
      if (!dynamic(i) || asleep_[i]) continue;
      dBodySetLinearVel(bodies_[i], v_B.x(), v_B.y(), v_B.z());
      dBodySetAngularVel(bodies_[i], 0, 0, 0);
    }
  }
  // Body i moves slower than the sleep's speed relative to velocity v_W, and turns slower than its spin.
  bool still_at(std::size_t i, const Vec3& v_W) const {
    const int id = static_cast<int>(i);
    return (linear_velocity(id) - v_W).norm() < set_.sleep_speed_m_s && angular_velocity(id).norm() < set_.sleep_spin_rad_s;
  }
  bool hand_turns() const { return angular_velocity(desc_.base) != Vec3::Zero(); }
  // A point between a body that moves and one that does not.
  bool touches_still(const ContactPoint& p) const { return moves(p.body_a) != moves(p.body_b); }
  // One step of the world carried asleep, with this step's contacts found (collide): false, and
  // awake, when they are not the points it fell asleep with (a body that moves has touched one
  // that does not), to be solved as any step.
  bool carry_asleep() {
    bool same = points_.size() == carried_points_.size();
    for (std::size_t k = 0; k < points_.size() && same; ++k) {
      const AsleepPoint& q = carried_points_[k];
      same = q.a == points_[k].body_a && q.b == points_[k].body_b && q.feature == points_[k].feature;
    }
    if (!same) {
      wake_carried();
      return false;
    }
    for (std::size_t k = 0; k < points_.size(); ++k) contacts_[k].f_a_W = carried_points_[k].f_a_W;
    const Vec3 v_B = linear_velocity(desc_.base);
    for (std::size_t i = 0; i < bodies_.size(); ++i) {
      if (!moves(static_cast<int>(i))) continue;
      const dReal* p = dBodyGetPosition(bodies_[i]);
      const Vec3 p_next = Vec3(p[0], p[1], p[2]) + desc_.time_step_s * v_B;
      dBodySetPosition(bodies_[i], p_next.x(), p_next.y(), p_next.z());
      dBodySetLinearVel(bodies_[i], v_B.x(), v_B.y(), v_B.z());
    }
    return true;
  }
  void wake_carried() {
    carried_asleep_ = false;
    carried_still_ = 0;
  }
  // A contact point of a body asleep, as it was when it fell asleep (its sample: `feature`).
  struct AsleepPoint {
    int a, b;
    long long feature;
    Vec3 f_a_W;
    Remembered r;
  };
  const AsleepPoint* asleep_point(const ContactPoint& p) const {
    for (const AsleepPoint& q : asleep_points_)
      if (q.a == p.body_a && q.b == p.body_b && q.feature == p.feature) return &q;
    return nullptr;
  }

  std::shared_ptr<const OdeModel> model_;
  const ModelDesc& desc_;
  const Settings& set_;
  std::vector<Pose> X_W0_;  // the poses of the last reset (the static bodies' until the next)
  dWorldID world_;
  dThreadingImplementationID threading_;
  std::unique_ptr<ContactQuery> query_;
  dJointGroupID contact_group_;
  std::vector<dBodyID> bodies_;
  std::vector<Vec3> com_;
  dJointID slider_[2] = {nullptr, nullptr};
  double q0_[2] = {0, 0};
  Vec3 axis_W_ = Vec3::UnitX();
  double motor_speed_ = 0, motor_force_ = 0;
  std::vector<Contact> contacts_;
  std::vector<dJointFeedback> feedback_;  // one per contact; ODE writes into them during the step
  std::vector<bool> reversed_;
  std::vector<bool> jointed_;    // the point became a joint (one of its bodies moves)
  std::vector<double> bound_N_;  // per point: friction force bound, < 0 for ODE's own pyramid
  std::vector<double> solved_bound_N_;  // per point: the bound of the solve last taken
  std::vector<int> match_;              // per point: last step's point it continues (last_), or -1
  std::vector<std::array<signed char, 2>> guess_;  // per point and friction axis: guess_friction's
  std::vector<char> pressed_;                      // per point: guessed pressed (add_pressed_rows)
  std::vector<dJointFeedback> pressed_fb_;         // per point: its pressed rows' (normal, axis 1, axis 2)
  std::vector<SavedBody> saved_;
  std::vector<Patch> patches_;
  std::vector<std::size_t> members_;      // the patches' points, patch after patch
  std::vector<int> role_;                 // per point: kOwn (friction of its own) or kNoFriction (a patch's)
  std::vector<char> used_;                // plan_friction's scratch
  std::vector<Vec3> dir1_;                // per point: its friction box's first axis
  std::vector<double> raw_fn_;            // per point: its solved normal force (before the patch's share)
  std::vector<dJointFeedback> patch_fb_;  // per patch: its friction joint's, its torsion motor's
  std::vector<Remembered> last_;  // last step's points and normal forces
  bool world_asleep_ = false;             // sleep: every body still, steps are skipped
  bool carried_asleep_ = false;           // sleep: every body still relative to the hand, carried along
  unsigned carried_still_ = 0;            // steps the world has been still relative to the moving hand
  std::vector<AsleepPoint> carried_points_;  // the contacts it fell asleep with, and their forces
  std::vector<unsigned> still_;           // per body: steps it has been still for
  std::vector<char> asleep_;              // per body: asleep (disabled in ODE)
  std::vector<AsleepPoint> asleep_points_;
  // scratch of collide(), kept so that a step allocates nothing
  std::vector<Pose> X_WB_;
  std::vector<ContactPoint> points_;
};

class OdeEngine final : public Engine {
 public:
  std::map<std::string, std::string> default_settings() const override { return setting_defaults(settings_table()); }
  std::string contact_handling() const override { return "core field contacts as ODE contact joints (dWorldStep)"; }
  std::shared_ptr<const Model> compile(const ModelDesc& d) const override { return std::make_shared<OdeModel>(d, settings_table(), "ode"); }
};

const char* const kCaps[] = {"core-contacts", "stiction", "kinematic-base", "coupled-fingers", "contact-forces", nullptr};

}  // namespace

FINGERFORGE_PLUGIN(FF_PLUGIN_ENGINE, "ode", "0.1.0", "Open Dynamics Engine 0.16 (dWorldStep, core contacts as contact joints)",
                   OdeEngine, kCaps)
