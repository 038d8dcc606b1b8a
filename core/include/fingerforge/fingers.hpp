// Finger pairs core makes itself: the scenario's base shapes (no cut-out) and the mount planes
// of any pair. The pair type and the finger frames are the SDK's (sdk/fingers.hpp).
#pragma once
#include "fingerforge/mesh.hpp"
#include "fingerforge/scenario.hpp"
#include "fingerforge/sdk/fingers.hpp"  // Side, FingerPair, X_TF_open/closed

namespace ff {

/// The scenario's base finger shapes (blocks and round fingers), no cut-out.
FingerPair base_fingers(const Scenario& s);
/// One base shape as a closed mesh in its finger frame.
TriMesh finger_shape_mesh(const FingerShape& shape);
/// Fills mount planes and TCP depth of a pair from its meshes and the scenario.
void set_mounts(FingerPair& pair, const Scenario& s);

}  // namespace ff
