// A layered depth image of a closed mesh, the type: on a regular grid of columns parallel to z,
// the intervals where each column's centre line is inside the solid. Core computes it (the
// imprint method's view of the object along the closing direction); generators get it through
// FingerHost::layered_depth_image (sdk/host.hpp). Part of the plugin SDK (header-only).
#pragma once
#include <utility>
#include <vector>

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

}  // namespace ff
