// From a method name and parameter values to a checked, printable finger pair: finds the
// generator plugin, resolves the values against its declared parameters, generates, and
// runs the printability checks on both fingers.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "fingerforge/clearance.hpp"
#include "fingerforge/sdk/fingers.hpp"
#include "fingerforge/printability.hpp"
#include "fingerforge/registry.hpp"

namespace ff {

/// Each plugin section of the scenario (fingers.<name>) handed to the fingers plugin of that
/// name or alias, which validates it (its parameters() reads it): an InputError at the section's
/// line and column when no plugin has that name, or the plugin's own when the section is wrong.
void check_finger_sections(const Scenario& s, const Registry& registry);

/// load_scenario, then check_finger_sections with the process's registry: what every command
/// that reads a scenario calls.
Scenario load_checked_scenario(const std::filesystem::path& file);

/// Start values for every parameter, replaced by `given` where it names one. A name that is
/// not declared is an InputError; a value outside [min, max] (or a changed fixed parameter)
/// is an InvalidDesign, which the optimizer scores as Q = 0.
ParamValues resolve_values(const std::vector<ParamSpec>& specs, const ParamValues& given);

/// Parses "name=value" terms (value in the parameter's unit).
ParamValues parse_param_terms(const std::vector<std::string>& terms);

struct FingerMethod {
  std::string plugin;  ///< plugin name
  PluginPtr<FingerGenerator> generator{nullptr, nullptr};
  std::vector<ParamSpec> params;
};

FingerMethod load_finger_method(const Registry& registry, const Scenario& s, const std::string& method);

struct GeneratedFingers {
  FingerPair pair;
  PrintCheck left_check, right_check;
  /// Measured (FCL) at the pair's closed pose, when its method defines one (IFM).
  std::optional<PairClearance> clearance;
};

/// Generates and checks a pair, and measures its clearance at its closed pose. InvalidDesign
/// when the generator refuses or a finger fails the printability checks (the message says
/// which finger and what).
GeneratedFingers generate_fingers(const FingerMethod& method, const Scenario& s, const TriMesh& object,
                                  const ParamValues& values);

}  // namespace ff
