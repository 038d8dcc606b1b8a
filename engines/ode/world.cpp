// The ODE binding of a world: bodies (dynamic ones with their mass, the gripper's base
// kinematic), the fingers' sliders and the rack that couples them, one step with its contact
// joints, and the forces read back. The step is dWorldStep, ODE's direct solver: with QuickStep
// the pinched object and both fingers drift sideways together, and QuickStep reorders
// constraints with ODE's global random generator, which would make results depend on the thread
// schedule. ODE's own collision (geoms, spaces, dCollide) is not used: contacts come from core.
#include "world.hpp"

#include <algorithm>
#include <cmath>

#include "fingerforge/sdk/finger_coupling.hpp"
#include "friction_box.hpp"
#include "friction_guess.hpp"

namespace ff::ode {

OdeWorld::OdeWorld(std::shared_ptr<const OdeModel> model)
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

OdeWorld::~OdeWorld() {
  dJointGroupDestroy(contact_group_);
  dWorldSetStepThreadingImplementation(world_, nullptr, nullptr);
  dWorldDestroy(world_);
  dThreadingFreeImplementation(threading_);
}

// What a world carries from one grasp to the next is ODE's world (its settings, its step
// memory), the bodies (mass; their state is set here in full) and this object's buffers. The
// sliders are made again because ODE fixes a slider's reference offset from the bodies' poses
// when it is made; the contact query is made again because it tracks contacts.
void OdeWorld::reset(const std::vector<Pose>& X_WB) {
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

void OdeWorld::set_base_velocity(const Vec3& v, const Vec3& w) {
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

void OdeWorld::set_finger_motor(double speed, double force) {
  if (speed != motor_speed_ || force != motor_force_) world_asleep_ = false, wake_carried();
  motor_speed_ = speed;
  motor_force_ = force;
}

void OdeWorld::set_finger_position(double q) {
  // Only valid before stepping: re-place the fingers q along their closing axes (set_body_pose wakes them).
  for (int side = 0; side < 2; ++side) {
    const int id = side == 0 ? desc_.finger_left : desc_.finger_right;
    set_body_pose(id, finger_pose_closed_by(X_W0_[id], axis_W_, side == 0, q));
  }
}

void OdeWorld::set_body_pose(int id, const Pose& X_WB) {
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
void OdeWorld::step() {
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
void OdeWorld::solve() {
  for (std::size_t i = 0; i < points_.size(); ++i) add_joint(points_[i], i);
  for (std::size_t k = 0; k < patches_.size(); ++k) add_patch_joints(k);
  dWorldStep(world_, desc_.time_step_s);
}

// Back to the state the step began in, its motor commands applied again, for another solve.
void OdeWorld::back_to_start() {
  restore_state();
  if (desc_.base >= 0) drive_fingers();
}

BodyState OdeWorld::body_state(int id) const {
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

double OdeWorld::finger_position(int side) const {
  return dJointGetSliderPosition(side == 0 ? slider_[0] : slider_[1]) + q0_[side];
}

void OdeWorld::add_body(int id, const BodyDesc& bd) {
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

void OdeWorld::add_gripper() {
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

void OdeWorld::drive_fingers() {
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
void OdeWorld::collide() {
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
void OdeWorld::add_joint(const ContactPoint& p, std::size_t i) {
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
void OdeWorld::add_pressed_rows(const ContactPoint& p, std::size_t i, dBodyID b1, dBodyID b2) {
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

Vec3 OdeWorld::pressed_force_on_first(std::size_t i) const {
  Vec3 f = Vec3::Zero();
  for (int r = 0; r < 3; ++r) {
    if (!has_pressed_row(i, r)) continue;
    const dJointFeedback& fb = pressed_fb_[3 * i + static_cast<std::size_t>(r)];
    f += Vec3(fb.f1[0], fb.f1[1], fb.f1[2]);
  }
  return f;
}

void OdeWorld::read_forces() {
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

Vec3 OdeWorld::linear_velocity(int id) const {  // of its centre of mass
  dBodyID b = id < 0 ? nullptr : bodies_[id];
  if (!b) return Vec3::Zero();
  const dReal* v = dBodyGetLinearVel(b);
  return Vec3(v[0], v[1], v[2]);
}

Vec3 OdeWorld::angular_velocity(int id) const {
  dBodyID b = id < 0 ? nullptr : bodies_[id];
  if (!b) return Vec3::Zero();
  const dReal* w = dBodyGetAngularVel(b);
  return Vec3(w[0], w[1], w[2]);
}

Vec3 OdeWorld::point_velocity(int id, const Vec3& p_W) const {
  dBodyID b = id < 0 ? nullptr : bodies_[id];
  if (!b) return Vec3::Zero();
  dVector3 v;
  dBodyGetPointVel(b, p_W.x(), p_W.y(), p_W.z(), v);
  return Vec3(v[0], v[1], v[2]);
}

}  // namespace ff::ode
