// A layered depth image of a closed mesh: on a regular grid of columns parallel to z, the
// z-values where each column's centre line crosses the surface. Consecutive pairs of crossings
// bound the intervals where the column is inside the solid. Used by the convex-part
// decomposition (collision.hpp) and by the imprint method (IFM), which needs exactly the
// per-column inside intervals of the object seen along the closing direction.
#pragma once
#include <vector>

#include "fingerforge/mesh.hpp"

namespace ff {

struct ColumnGrid {
  double x0 = 0, y0 = 0;  ///< centre of column (0, 0)
  double dx = 0, dy = 0;  ///< column spacing
  int nx = 0, ny = 0;
  double x(int i) const { return x0 + dx * i; }
  double y(int j) const { return y0 + dy * j; }
};

struct DepthImage {
  ColumnGrid grid;
  /// intervals[j * nx + i]: sorted [z_in, z_out] pairs where column (i, j) is inside the mesh
  std::vector<std::vector<std::pair<double, double>>> intervals;
  const std::vector<std::pair<double, double>>& at(int i, int j) const { return intervals[j * grid.nx + i]; }
};

/// Casts every column of the grid against the mesh (already in the frame whose z is the
/// viewing direction; outward normals). Inside is where the winding number of the crossings
/// is positive, so a column through a shared edge or vertex counts it once; an interval left
/// open at the end (an open mesh) is dropped. O(triangles × columns each covers).
DepthImage layered_depth_image(const TriMesh& mesh, const ColumnGrid& grid);

}  // namespace ff
