// Engine features: the capability strings an engine plugin declares (FINGERFORGE_PLUGIN's list)
// that core relies on, checked by name before a command uses the engine (gz-physics style). An
// engine without one is refused with the feature, what needs it and the features it has,
// instead of running a protocol it cannot follow.
#pragma once
#include <string>
#include <vector>

#include "fingerforge/registry.hpp"

namespace ff {

/// The base follows World::set_base_velocity exactly (it is kinematic, never pushed back).
inline constexpr const char* kFeatureKinematicBase = "kinematic-base";
/// One motor closes both fingers symmetrically (World::set_finger_motor), as a parallel gripper.
inline constexpr const char* kFeatureCoupledFingers = "coupled-fingers";

/// What the grasp protocol (grasp.hpp) drives: every simulating command needs these.
inline const std::vector<std::string>& grasp_protocol_features() {
  static const std::vector<std::string> f{kFeatureKinematicBase, kFeatureCoupledFingers};
  return f;
}

/// Throws InputError unless `engine` declares every feature in `needed`, naming the first one
/// missing, `needed_by`, and the features it has.
void require_engine_features(const PluginInfo& engine, const std::vector<std::string>& needed, const std::string& needed_by);

}  // namespace ff
