// Sleep: a body that has stayed still is not solved again (`sleep_steps`, `sleep_speed_mm_s`,
// `sleep_spin_deg_s`; docs/engines.md, ODE).
#include "world.hpp"

#include <algorithm>

namespace ff::ode {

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
void OdeWorld::wake(int id) {
  if (!asleep(id)) return;
  asleep_[static_cast<std::size_t>(id)] = 0;
  still_[static_cast<std::size_t>(id)] = 0;
  dBodyEnable(bodies_[id]);
  std::erase_if(asleep_points_, [id](const AsleepPoint& q) { return q.a == id || q.b == id; });
}

// Before this step's joints are made: a body asleep that a body that moves now touches wakes,
// and so on through bodies asleep that touch it.
void OdeWorld::wake_touched() {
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
void OdeWorld::fall_asleep() {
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
void OdeWorld::fall_asleep_carried() {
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
bool OdeWorld::still_at(std::size_t i, const Vec3& v_W) const {
  const int id = static_cast<int>(i);
  return (linear_velocity(id) - v_W).norm() < set_.sleep_speed_m_s && angular_velocity(id).norm() < set_.sleep_spin_rad_s;
}

// One step of the world carried asleep, with this step's contacts found (collide): false, and
// awake, when they are not the points it fell asleep with (a body that moves has touched one
// that does not), to be solved as any step.
bool OdeWorld::carry_asleep() {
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

void OdeWorld::wake_carried() {
  carried_asleep_ = false;
  carried_still_ = 0;
}

const AsleepPoint* OdeWorld::asleep_point(const ContactPoint& p) const {
  for (const AsleepPoint& q : asleep_points_)
    if (q.a == p.body_a && q.b == p.body_b && q.feature == p.feature) return &q;
  return nullptr;
}

}  // namespace ff::ode
