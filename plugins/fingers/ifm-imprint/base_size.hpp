// The size of an imprinted finger's base as design parameters. A block finger's face width
// (along y_F) decides which edges of the part lie under it: a face narrower than the part's
// face sees no edge across it and so cannot push the part back along that axis. The standoff
// (how far both faces stand forward of the jaws' face planes, along x_F) decides how deep the
// fingers can close past first contact within the gripper's stroke, and so how tall the
// imprint's walls and funnel can be. It is one number for both fingers so that both still
// touch the part at the same travel: an uneven standoff would have the coupled fingers push
// the part sideways in its fixture to centre it. Both default to the scenario's base shape, fixed (the paper's fingers);
// a scenario frees them by giving bounds under fingers.ifm.parameters.
#pragma once
#include <vector>

#include "fingerforge/sdk/fingers.hpp"
#include "height_field_solid.hpp"

namespace ff::ifm {

/// width_left/right (mm, block fingers only) and standoff (mm, both fingers), fixed at the
/// scenario's base (standoff 0) unless it overrides them.
std::vector<ParamSpec> base_size_parameters(const Scenario& s);

/// The base shape of one finger with its size parameters applied (values in parameter units).
struct SizedBase {
  FingerShape shape;
  /// The face at x_F = standoff (0: the jaw's face plane). A block grows forward by it (its
  /// back stays on the jaw); a round finger moves forward whole.
  double standoff_m = 0;
};
SizedBase sized_base(const Scenario& s, Side side, const ParamValues& values);
/// Its height field at `cell_m`: what the imprint cuts into.
HeightFieldSolid sized_base_field(const Scenario& s, Side side, const ParamValues& values, double cell_m);

}  // namespace ff::ifm
