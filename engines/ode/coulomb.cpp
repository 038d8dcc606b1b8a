// Coulomb's law after each solve of a step, and the step solved again until it holds; each
// contact's first bound from last step's point of the same pair (the warm start); and the
// check, for tests, that a guessed solve is its bounded problem's solution.
#include "world.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "friction_box.hpp"
#include "friction_guess.hpp"

namespace ff::ode {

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
bool OdeWorld::coulomb_holds() {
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
Vec3 OdeWorld::tangential_velocity(int a, int b, const Vec3& p_W, const Vec3& n_W) const {
  const Vec3 v = point_velocity(a, p_W) - point_velocity(b, p_W);
  return v - v.dot(n_W) * n_W;
}

// Body a's velocity on body b at point p as the solve's rows see it: their lever arms run from
// where the bodies' centres of mass were when the step began (saved_), not where the step
// left them (slip_velocity's), which differ by a body's turn over the step — micrometres per
// second on a part turning in the fingers, as much as a check of a slip's sign must not miss.
Vec3 OdeWorld::row_velocity(const ContactPoint& p) const {
  auto at = [&](int id) {
    if (id < 0 || !bodies_[id]) return Vec3(Vec3::Zero());
    const SavedBody& s = saved_[static_cast<std::size_t>(id)];
    return Vec3(linear_velocity(id) + angular_velocity(id).cross(p.p_W - Vec3(s.p[0], s.p[1], s.p[2])));
  };
  return at(p.body_a) - at(p.body_b);
}

// Each point's first friction bound: μ times the normal force of last step's nearest point of
// the same pair (within kMatch_m, in body a's frame), or ODE's pyramid for a new point.
void OdeWorld::warm_bounds() {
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

void OdeWorld::remember_bounds() {
  last_.clear();
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (jointed_[i]) last_.push_back(remembered(i));
    else if (const AsleepPoint* q = asleep_point(points_[i])) last_.push_back(q->r);  // for the step it wakes in
  }
}

// Point i of the step just solved, as the next step's warm start.
Remembered OdeWorld::remembered(std::size_t i) const {
  const ContactPoint& p = points_[i];
  const Vec3 p_A = point_in_a(p), f = contacts_[i].f_a_W;
  // the friction and the bound it was solved with: the next step's guess (guess_friction)
  const double bound = role_[i] == kOwn ? solved_bound_N_[i] : -1.0;
  return {p.body_a, p.body_b, p_A, std::max(0.0, raw_fn_[i]), f - f.dot(p.n_W) * p.n_W, bound};
}

// `check_guesses` (off by default; for tests): a solve whose guesses all held is taken again
// from the same state with every row bounded, the problem the guesses stand for, and the two
// must end in the same state — the guess's claim, checked at every solve it makes. On the
// physics tests' grasps they end at most 1.05e-9 m/s apart; a difference beyond kCheckTol_m_s
// (at a lever of kCheckArm_m for spins) is an error, recorded as a `failure: simulation` of the
// grasp. (The bracket IFM pinch, ill-conditioned, exceeds it in 1 % of its solves, up to
// 2.7e-7 m/s: docs/engines.md.) The guessed solve's state is kept.
void OdeWorld::check_guess() {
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
  save_bodies(bodies_, guessed);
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
  restore_bodies(bodies_, guessed);
  guess_ = guess;
  pressed_ = pressed;
  if (worst > kCheckTol_m_s) {
    char msg[160];
    std::snprintf(msg, sizeof msg, "ODE: a guessed solve is not its bounded problem's solution (check_guesses): velocities %.3g m/s apart", worst);
    throw std::runtime_error(msg);
  }
}

}  // namespace ff::ode
