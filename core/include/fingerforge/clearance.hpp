// The measured clearance of a finger pair at the pose it was made to hold the object in (the
// imprint pose of IFM fingers), by FCL: exact distances and collisions between the object's
// mesh and each finger's mesh (a bounding-volume hierarchy per mesh, triangle against
// triangle). It is independent of the distance fields the simulation uses, so it also checks
// them: an imprint made with clearance c should measure about c, and never overlap the object.
//
// Besides the smallest distance, two numbers a gripper can act on, both along the finger's
// closing axis: the play (how much further the finger can close before it touches the object)
// and, when they touch or overlap, the overlap (how far the finger must back off to clear it).
// FCL's own penetration depth of two meshes is a per-triangle-pair estimate that is arbitrary
// for coincident faces (a zero-clearance imprint), hence the back-off measure instead.
#pragma once
#include <optional>

#include "fingerforge/fingers.hpp"
#include "fingerforge/mesh.hpp"
#include "fingerforge/pose.hpp"
#include "fingerforge/scenario.hpp"

namespace ff {

struct FingerClearance {
  double distance_m = 0;    ///< smallest distance between object and finger surfaces; 0 if they touch
  bool intersects = false;  ///< the meshes touch or overlap
  double overlap_m = 0;     ///< if so: back-off along the closing axis that clears them (±1 µm)
  /// if not: further closing travel until they touch (±1 µm); nullopt: none within the stroke
  std::optional<double> play_m;
  Vec3 p_TO_nearest = Vec3::Zero();  ///< nearest point on the object, TCP frame (when apart)
  Vec3 p_TF_nearest = Vec3::Zero();  ///< nearest point on the finger, TCP frame (when apart)
};

struct PairClearance {
  FingerClearance left, right;
  double travel_m = 0;   ///< each finger's travel from open at that pose
  Pose X_TO;             ///< the object's pose in the TCP frame at that pose
};

/// The clearance of the pair at its closed pose (FingerPair::closed_travel_m); nullopt when the
/// pair defines none. `object` is in its object frame (m), the fingers in their finger frames.
std::optional<PairClearance> closed_clearance(const Scenario& s, const TriMesh& object, const FingerPair& pair);

}  // namespace ff
