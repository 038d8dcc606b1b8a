// Collision geometry prepared once in core: every solid is decomposed into axis-aligned boxes
// (in its own frame) by voxelizing it on a grid fitted to its bounding box and merging filled
// cells greedily into as few boxes as possible. Why boxes: every engine collides boxes with a
// multi-point contact manifold natively (ODE dBox, Bullet btBoxShape), which is what holds a
// pinched object still (DEPENDENCIES.md: one-point convex contacts let it spin out, triangle
// meshes explode). The price is a surface error of at most half a cell; a block finger or a
// box-shaped solid whose sizes are whole numbers of cells is reproduced exactly.
#pragma once
#include <memory>

#include "fingerforge/engine_api.hpp"
#include "fingerforge/mesh.hpp"

namespace ff {

/// Decomposes a closed mesh into boxes with cells of about cell_m (adjusted per axis so that a
/// whole number of cells spans the bounding box).
CollisionGeometry decompose_into_boxes(const TriMesh& mesh, double cell_m);

/// Memoized decomposition keyed by the mesh's content and the cell size (thread-safe).
std::shared_ptr<const CollisionGeometry> cached_decomposition(const TriMesh& mesh, double cell_m);

/// Penetration depth of two oriented boxes by the separating-axis test over all 15 axes
/// (face normals of both and their edge cross products): > 0 overlapping by that much along
/// the best axis, ≤ 0 separated. Engine-independent, so the "gripper starts inside something"
/// check gives the same answer on every engine.
double box_penetration(const Pose& X_WA, const Vec3& half_a, const Pose& X_WB, const Vec3& half_b);
/// Deepest penetration between any part of geometry a (at X_WA) and any of b (at X_WB).
double max_penetration(const CollisionGeometry& a, const Pose& X_WA, const CollisionGeometry& b, const Pose& X_WB);

/// Volume covered by the boxes (for checks against the mesh volume).
double total_volume(const CollisionGeometry& g);

}  // namespace ff
