// A finger pair: the two finger solids, each in its own finger frame F (see docs/frames.md):
// the inner (contact) face in the plane x_F = 0 with the body at x_F < 0, the tip at z_F = 0,
// the finger extending to z_F = −length, centred on y_F = 0. The left finger's frame is the
// TCP frame shifted along −x_T; the right finger's is rotated by π about z_T and shifted along
// +x_T, so both fingers close along their own +x_F.
#pragma once
#include <limits>
#include <map>
#include <string>

#include "fingerforge/mesh.hpp"
#include "fingerforge/scenario.hpp"

namespace ff {

enum class Side { Left, Right };
const char* to_string(Side s);

struct FingerPair {
  TriMesh left, right;       ///< metres, in their finger frames
  std::string description;   ///< e.g. "base shapes" or "pfo-openscad diameter=10 ..."
  std::string method;        ///< generator that made them ("base" for the scenario's base shapes)
  std::map<std::string, double> params;  ///< the values they were made with (parameter units)
  /// The mounting face of each finger: the plane z_F = mount_z (its back end), normal −z_F,
  /// where it is bolted to the gripper's jaw. The TCP lies tcp_depth in front of the tips.
  double mount_z_left_m = 0, mount_z_right_m = 0;
  double tcp_depth_m = 0;
  /// The pose the pair was made to hold the object in, for a method that defines one (IFM:
  /// the imprint pose): each finger closed by closed_travel_m from open, the object moved from
  /// its nominal grasp pose by closed_shift_x_T_m along x_T (centred between the coupled
  /// fingers). NaN travel: the method defines no such pose (PFO fingers touch where they touch).
  double closed_travel_m = std::numeric_limits<double>::quiet_NaN();
  double closed_shift_x_T_m = 0;
  const TriMesh& mesh(Side s) const { return s == Side::Left ? left : right; }
};

/// The scenario's base finger shapes (blocks and round fingers), no cut-out.
FingerPair base_fingers(const Scenario& s);
/// One base shape as a closed mesh in its finger frame.
TriMesh finger_shape_mesh(const FingerShape& shape);
/// Pose of a finger frame in the TCP frame with the gripper fully open.
Pose X_TF_open(const Scenario& s, Side side);
/// Pose of a finger frame in the TCP frame with the finger closed by travel_m from open.
Pose X_TF_closed(const Scenario& s, Side side, double travel_m);
/// Fills mount planes and TCP depth of a pair from its meshes and the scenario.
void set_mounts(FingerPair& pair, const Scenario& s);

}  // namespace ff
