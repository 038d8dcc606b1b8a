// What a contact point carries from one step to the next: where it was on its body a, its
// normal force, its friction and the bound that friction was solved with. The next step's
// points are matched to these (warm_bounds) to start their friction where it was; a body asleep
// keeps its points' forces as they were when it fell asleep.
#pragma once
#include "fingerforge/sdk/engine.hpp"

namespace ff::ode {

struct Remembered {
  int a, b;
  Vec3 p_A;
  double fn_N;
  Vec3 f_t_W;      // its friction on a
  double bound_N;  // its friction's bound (< 0: ODE's pyramid, or a patch's)
};

/// A contact point of a body asleep, as it was when it fell asleep (its sample: `feature`).
struct AsleepPoint {
  int a, b;
  long long feature;
  Vec3 f_a_W;
  Remembered r;
};

}  // namespace ff::ode
