// What the engine needs of ODE itself, below the world: a thread set up for ODE (its error
// handlers, its per-thread data), rotations in ODE's layout, and a body's state saved and put
// back (a step taken again from where it began).
#pragma once
#include <ode/ode.h>

#include <vector>

#include "fingerforge/sdk/engine.hpp"

namespace ff::ode {

/// ODE initialised once per process and its data allocated once per thread; ODE's errors
/// become exceptions (core records them as a `failure: simulation`) and its messages are
/// counted, not printed.
void ensure_ode_thread();

void to_ode(const Mat3& R, dMatrix3 out);
Mat3 from_ode(const dReal* R);

/// A body's state before a step, to take the step again.
struct SavedBody {
  dVector3 p, v, w;
  dQuaternion q;
};
/// Every body's state (a null body, which ODE does not hold, keeps its slot).
void save_bodies(const std::vector<dBodyID>& bodies, std::vector<SavedBody>& saved);
void restore_bodies(const std::vector<dBodyID>& bodies, const std::vector<SavedBody>& saved);

}  // namespace ff::ode
