// A finger pair: the two finger solids, each in its own finger frame F (see docs/frames.md):
// the inner (contact) face in the plane x_F = 0 with the body at x_F < 0, the tip at z_F = 0,
// the finger extending to z_F = −length, centred on y_F = 0. The left finger's frame is the
// TCP frame shifted along −x_T; the right finger's is rotated by π about z_T and shifted along
// +x_T, so both fingers close along their own +x_F.
#pragma once
#include <string>

#include "fingerforge/mesh.hpp"
#include "fingerforge/scenario.hpp"

namespace ff {

struct FingerPair {
  TriMesh left, right;       ///< metres, in their finger frames
  std::string description;   ///< e.g. "base shapes" or "pfo diameter=10 ..."
};

/// The scenario's base finger shapes (blocks and round fingers), no cut-out.
FingerPair base_fingers(const Scenario& s);
/// One base shape as a closed mesh in its finger frame.
TriMesh finger_shape_mesh(const FingerShape& shape);

}  // namespace ff
