// A friction patch (`friction_patch_deg`): a pair's points whose normals lie within that angle
// carry their friction as one contact joint at their centre of pressure and a torsion motor
// about their normal — a soft finger's friction (friction_patches.cpp says how and why).
#pragma once
#include <cstddef>

#include "fingerforge/sdk/engine.hpp"

namespace ff::ode {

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

}  // namespace ff::ode
