// Is a finger mesh printable? The project's own checks, run on every generated finger:
// closed, 2-manifold, consistently and outward oriented, no degenerate triangles, no
// self-intersections, and no wall thinner than the printable minimum.
#pragma once
#include <cstddef>
#include <string>

#include "fingerforge/mesh.hpp"

namespace ff {

struct PrintCheck {
  MeshTopology topology;
  std::size_t self_intersections = 0;  ///< pairs of triangles without a common vertex that cross
  double volume_m3 = 0;                ///< signed: negative means inward-facing normals
  double min_wall_m = 0;               ///< thinnest material along the closing axis (see below)
  bool printable(double min_wall_required_m) const;
  /// Empty when printable; otherwise one line per problem.
  std::string problems(double min_wall_required_m) const;
};

/// Pairs of triangles that do not share a vertex and whose interiors cross (an edge of one
/// pierces the other). Uniform-grid broad phase, so near-linear in the triangle count.
std::size_t count_self_intersections(const TriMesh& mesh);

/// The thinnest wall of a finger along its closing axis x_F: on a grid of columns parallel to
/// x (spacing cell_m), the shortest inside interval among columns whose eight neighbours are
/// inside too. Excluding silhouette columns keeps the grazing chords at the rim of a round
/// finger from counting as walls; cut-outs, slots and imprints thin the finger along x, which is
/// what this measures. 0 for an empty mesh.
double min_wall_along_x(const TriMesh& mesh, double cell_m);

PrintCheck check_printable(const TriMesh& mesh, double cell_m);

}  // namespace ff
