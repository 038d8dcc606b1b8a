// One PFO finger: the scenario's OpenSCAD script rendered headless for one side, with
// `-D finger="left"|"right"` and `-D name=value` for every value given (name as declared under
// fingers.pfo.parameters, in its own unit), and the check that the scenario has that section.
// Shared by pfo-openscad and pfo-ifm, whose body it is.
#pragma once
#include "fingerforge/sdk/fingers.hpp"

namespace ff::pfo {

/// The scenario's PFO section (`fingers.pfo:`, or `fingers.pfo-openscad:`), read by this plugin.
struct PfoSpec {
  std::filesystem::path script;   ///< the finger script (.scad), relative to the scenario's folder
  std::vector<ParamSpec> params;  ///< its parameters (`parameters:`, name_mm / name_deg keys)
  double timeout_s = 120;         ///< one openscad render; longer is an error naming the script
};

/// The scenario's PFO section, checked (file:line:column errors); an InputError naming the
/// method that needs it when the scenario has none.
PfoSpec section(const Scenario& s, const std::string& method);

/// The finger's closed mesh in its finger frame (m). A script that fails, hangs past the
/// section's timeout, or draws nothing is an InvalidDesign naming the script and the side.
TriMesh render_finger(const FingerHost& host, const PfoSpec& pfo, const ParamValues& values, Side side);

}  // namespace ff::pfo
