// Triangle meshes: an indexed vertex list (metres inside the program) and the analyses that
// decide whether a mesh can stand for a solid (closed, 2-manifold, consistently oriented) and
// what its mass properties are.
#pragma once
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "fingerforge/pose.hpp"
#include "fingerforge/sdk/mesh.hpp"

namespace ff {

/// Edge-use statistics of a mesh: what makes it a valid boundary of a solid or not.
struct MeshTopology {
  std::size_t edges = 0;
  std::size_t open_edges = 0;          ///< used by one triangle
  std::size_t non_manifold_edges = 0;  ///< used by more than two triangles
  std::size_t misoriented_edges = 0;   ///< two triangles traverse it in the same direction
  std::size_t degenerate_triangles = 0;
  bool closed() const { return open_edges == 0 && non_manifold_edges == 0; }
  bool consistently_oriented() const { return misoriented_edges == 0; }
};

/// Uniform-density mass properties of a closed mesh.
struct MassProperties {
  double volume_m3 = 0;
  Vec3 p_com = Vec3::Zero();          ///< centre of mass in the mesh frame, m
  Mat3 I_com = Mat3::Zero();          ///< inertia about the centre of mass, kg·m² (for the mass given)
  double mass_kg = 0;
};

/// Merges vertices at identical positions and drops triangles that collapse to a line or point.
/// Returns the number of triangles dropped.
std::size_t weld(TriMesh& mesh);

double surface_area(const TriMesh& mesh);
/// Signed volume (positive for outward-facing orientation), m³.
double signed_volume(const TriMesh& mesh);
MeshTopology analyze_topology(const TriMesh& mesh);
/// Mass properties for a solid of the given mass; volume must be non-zero.
MassProperties mass_properties(const TriMesh& mesh, double mass_kg);

/// Concatenates b into a (no welding).
void append(TriMesh& a, const TriMesh& b);
/// Flips the orientation of every triangle.
void flip(TriMesh& mesh);

/// Where the line p + t·d crosses triangle i of the mesh, either facing (Möller–Trumbore): t, or
/// nothing when it misses. `edge_tol` widens the triangle in barycentric terms, so that a line
/// through an edge shared by two triangles hits both.
std::optional<double> line_triangle(const TriMesh& mesh, std::size_t i, const Vec3& p, const Vec3& d, double edge_tol = 0);

/// Throws InputError naming `what` unless the mesh is a closed 2-manifold with outward normals.
void require_solid(const TriMesh& mesh, const std::string& what);

/// An axis-aligned box as a closed mesh (12 triangles).
TriMesh make_box_mesh(const Vec3& half_extents, const Pose& X = Pose::Identity());
/// A cylinder along z, closed, with the given segment count.
TriMesh make_cylinder_mesh(double radius, double length, int segments, const Pose& X = Pose::Identity());

}  // namespace ff
