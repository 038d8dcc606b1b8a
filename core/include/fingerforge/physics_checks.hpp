// Analytic checks of an engine, for cross-engine reports (`fingerforge compare`): a box at
// rest on a slab, on an incline below and above the friction angle, and in free fall, each
// measured against mechanics. The physics tests check the same cases with their own code.
#pragma once
#include <string>
#include <vector>

#include "fingerforge/sdk/engine.hpp"

namespace ff {

struct PhysicsCheck {
  std::string name;      ///< e.g. "incline θ*+3°: acceleration"
  double measured = 0;   ///< in `unit`
  double expected = 0;
  double tolerance = 0;  ///< |measured − expected| ≤ tolerance passes
  std::string unit;
  bool pass() const { return std::abs(measured - expected) <= tolerance; }
};

/// 50 g, 30 mm cube, μ = 0.4, 1 ms steps; engine settings as given. An engine without
/// stiction (regularized friction, setting transition_velocity_mm_s) is held to its predicted
/// creep speed below the friction angle instead of to standing still.
std::vector<PhysicsCheck> analytic_checks(const Engine& engine, const std::map<std::string, std::string>& settings = {},
                                          bool stiction = true);

}  // namespace ff
