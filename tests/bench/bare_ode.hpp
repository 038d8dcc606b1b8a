// The grasp protocol on bare ODE with a box pinch (bare_ode.cpp): the bench's reference row.
#pragma once

namespace ff::bench {

struct BareGrasp {
  double wall_ms = 0;
  long steps = 0;
  double object_lifted_m = 0;  ///< how far the cube rose: ≈ the lift (50 mm) when it was held
  /// By phase, in the framework's order (place, approach, close, lift, hold; place: building
  /// the world): wall ms and steps, to set beside GraspRecord::phase_cost.
  double phase_ms[5] = {0, 0, 0, 0, 0};
  long phase_steps[5] = {0, 0, 0, 0, 0};
};

/// One grasp, world built and destroyed inside the timing (as the framework's grasps are).
/// ode_auto_disable: with ODE's own sleep of still bodies on, at the thresholds of the
/// framework's ODE plugin (sleep_steps 20, 0.02 mm/s, 0.1°/s): what bare ODE costs when it too
/// skips what does not move.
BareGrasp bare_ode_box_pinch(bool ode_auto_disable = false);

}  // namespace ff::bench
