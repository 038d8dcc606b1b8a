// The first solve of a step, and each further Coulomb pass, guessed from the solve before and
// checked (`guess_friction`, `guess_pressed`, `guess_passes`; on by default).
#include "friction_guess.hpp"

#include <cmath>

#include "world.hpp"

namespace ff::ode {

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
void OdeWorld::guess_friction() {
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
void OdeWorld::guess_again() {
  clear_guesses();
  if (!set_.guess_friction || !set_.guess_passes) return;
  for (std::size_t i = 0; i < points_.size(); ++i)
    if (jointed_[i] && role_[i] == kOwn && bound_N_[i] > 0) guess_point(i, remembered(i));
}

// Point i's guess from a solve r of it (its friction, the bound it was solved with, its normal
// force): none where that solve had no bound of its own (ODE's pyramid, or a patch's).
void OdeWorld::guess_point(std::size_t i, const Remembered& r) {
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

void OdeWorld::clear_guesses() {
  guess_.assign(points_.size(), {kBounded, kBounded});
  pressed_.assign(points_.size(), 0);
}

// A fixed axis's friction, on body a (the bound along the axis, its sign guessed).
Vec3 OdeWorld::fixed_friction(std::size_t i) const {
  Vec3 f = Vec3::Zero();
  for (int k = 0; k < 2; ++k)
    if (const double sign = fixed_sign(guess_[i][k]); sign != 0) f += sign * bound_N_[i] * axis(i, k);
  return f;
}

void OdeWorld::apply_fixed_friction(std::size_t i, dBodyID a, dBodyID b) {
  const Vec3 f = fixed_friction(i), &p = points_[i].p_W;
  if (f.squaredNorm() == 0) return;
  if (a) dBodyAddForceAtPos(a, f.x(), f.y(), f.z(), p.x(), p.y(), p.z());
  if (b) dBodyAddForceAtPos(b, -f.x(), -f.y(), -f.z(), p.x(), p.y(), p.z());
}

// Whether the pass just solved must be taken again; wrong_guesses: the pass's count so far.
bool OdeWorld::guess_failed(int& wrong_guesses) {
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

}  // namespace ff::ode
