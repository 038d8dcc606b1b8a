// TriMesh ⇄ CGAL::Surface_mesh on exact (EPECK) coordinates, for the translation units that do
// booleans (finger_mount.cpp, solid_boolean.cpp). Exact construction, because the solids they
// combine share faces and edges by construction, and coincident geometry is where
// floating-point booleans fail. Each TU that includes this takes ~50 s and ~2 GB to compile.
#pragma once
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <map>
#include <vector>

#include "fingerforge/mesh.hpp"

namespace ff::cgal {

using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;

inline Mesh to_cgal(const TriMesh& m) {
  Mesh out;
  std::vector<Mesh::Vertex_index> v;
  v.reserve(m.vertices.size());
  for (const Vec3& p : m.vertices) v.push_back(out.add_vertex(Point(p.x(), p.y(), p.z())));
  for (const auto& t : m.triangles) out.add_face(v[t[0]], v[t[1]], v[t[2]]);
  return out;
}

/// Back to doubles; faces with more than three corners are fanned.
inline TriMesh from_cgal(const Mesh& m) {
  TriMesh out;
  std::map<Mesh::Vertex_index, int> index;
  for (Mesh::Vertex_index vi : m.vertices()) {
    const Point& p = m.point(vi);
    index[vi] = static_cast<int>(out.vertices.size());
    out.vertices.emplace_back(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
  }
  for (Mesh::Face_index f : m.faces()) {
    std::vector<int> ids;
    for (Mesh::Vertex_index vi : CGAL::vertices_around_face(m.halfedge(f), m)) ids.push_back(index[vi]);
    for (std::size_t k = 1; k + 1 < ids.size(); ++k) out.triangles.push_back({ids[0], ids[k], ids[k + 1]});
  }
  return out;
}

}  // namespace ff::cgal
