#include "fingerforge/depth_image.hpp"

#include <algorithm>
#include <cmath>

namespace ff {

DepthImage layered_depth_image(const TriMesh& mesh, const ColumnGrid& g) {
  DepthImage img;
  img.grid = g;
  std::vector<std::vector<double>> hits(static_cast<std::size_t>(g.nx) * g.ny);
  for (const auto& t : mesh.triangles) {
    const Vec3& a = mesh.vertices[t[0]];
    const Vec3& b = mesh.vertices[t[1]];
    const Vec3& c = mesh.vertices[t[2]];
    // 2-D edge functions of the projected triangle; skip triangles seen edge-on.
    const double area = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (area == 0.0) continue;
    const double minx = std::min({a.x(), b.x(), c.x()}), maxx = std::max({a.x(), b.x(), c.x()});
    const double miny = std::min({a.y(), b.y(), c.y()}), maxy = std::max({a.y(), b.y(), c.y()});
    const int i0 = std::max(0, static_cast<int>(std::ceil((minx - g.x0) / g.dx)));
    const int i1 = std::min(g.nx - 1, static_cast<int>(std::floor((maxx - g.x0) / g.dx)));
    const int j0 = std::max(0, static_cast<int>(std::ceil((miny - g.y0) / g.dy)));
    const int j1 = std::min(g.ny - 1, static_cast<int>(std::floor((maxy - g.y0) / g.dy)));
    for (int j = j0; j <= j1; ++j) {
      // The sample point is nudged by an irrational fraction of a cell so that it never lies
      // exactly on a shared edge or vertex: every column then crosses a closed surface an even
      // number of times, without a tie-breaking rule.
      const double py = g.y(j) + 0.3183098861837907e-6 * g.dy;
      for (int i = i0; i <= i1; ++i) {
        const double px = g.x(i) + 0.2718281828459045e-6 * g.dx;
        const double w0 = (b.x() - px) * (c.y() - py) - (c.x() - px) * (b.y() - py);
        const double w1 = (c.x() - px) * (a.y() - py) - (a.x() - px) * (c.y() - py);
        const double w2 = area - w0 - w1;
        const bool inside = area > 0 ? (w0 >= 0 && w1 >= 0 && w2 >= 0) : (w0 <= 0 && w1 <= 0 && w2 <= 0);
        if (!inside) continue;
        const double z = (w0 * a.z() + w1 * b.z() + w2 * c.z()) / area;
        hits[static_cast<std::size_t>(j) * g.nx + i].push_back(z);
      }
    }
  }
  img.intervals.resize(hits.size());
  for (std::size_t k = 0; k < hits.size(); ++k) {
    auto& h = hits[k];
    std::sort(h.begin(), h.end());
    for (std::size_t m = 0; m + 1 < h.size(); m += 2) img.intervals[k].push_back({h[m], h[m + 1]});
  }
  return img;
}

}  // namespace ff
