// Triangle meshes as they cross the plugin boundary: an indexed vertex list in metres, and the
// three operations every generator needs on one. The analyses (topology, mass, printability)
// are core's, run on what a generator returns. Part of the plugin SDK (header-only).
#pragma once
#include <array>
#include <cstddef>
#include <vector>

#include "fingerforge/sdk/pose.hpp"

namespace ff {

struct TriMesh {
  std::vector<Vec3> vertices;                 ///< positions, m
  std::vector<std::array<int, 3>> triangles;  ///< counter-clockwise seen from outside

  std::size_t triangle_count() const { return triangles.size(); }
  bool empty() const { return triangles.empty(); }
};

struct Aabb {
  Vec3 min = Vec3::Constant(0);
  Vec3 max = Vec3::Constant(0);
  Vec3 size() const { return max - min; }
  Vec3 center() const { return 0.5 * (min + max); }
};

/// Axis-aligned bounding box of the vertices (all zero for an empty mesh).
inline Aabb bounding_box(const TriMesh& mesh) {
  Aabb box;
  if (mesh.vertices.empty()) return box;
  box.min = box.max = mesh.vertices.front();
  for (const Vec3& v : mesh.vertices) {
    box.min = box.min.cwiseMin(v);
    box.max = box.max.cwiseMax(v);
  }
  return box;
}

/// Moves every vertex by X (the mesh's frame becomes X's parent frame).
inline void transform(TriMesh& mesh, const Pose& X) {
  for (Vec3& v : mesh.vertices) v = X * v;
}

/// Scales every vertex about the origin (e.g. 1e-3 for a mesh written in mm).
inline void scale(TriMesh& mesh, double factor) {
  for (Vec3& v : mesh.vertices) v *= factor;
}

}  // namespace ff
