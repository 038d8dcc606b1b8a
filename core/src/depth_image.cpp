#include "fingerforge/depth_image.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ff {

DepthImage layered_depth_image(const TriMesh& mesh, const ColumnGrid& g) {
  DepthImage img;
  img.grid = g;
  std::vector<std::vector<std::pair<double, int>>> hits(static_cast<std::size_t>(g.nx) * g.ny);
  for (const auto& t : mesh.triangles) {
    const Vec3& a = mesh.vertices[t[0]];
    const Vec3& b = mesh.vertices[t[1]];
    const Vec3& c = mesh.vertices[t[2]];
    // 2-D edge functions of the projected triangle; skip triangles seen edge-on.
    const double area = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (area == 0.0) continue;
    const double minx = std::min({a.x(), b.x(), c.x()}), maxx = std::max({a.x(), b.x(), c.x()});
    const double miny = std::min({a.y(), b.y(), c.y()}), maxy = std::max({a.y(), b.y(), c.y()});
    // The sample points are nudged by an irrational fraction of a cell so that they rarely lie
    // exactly on a shared edge or vertex (the winding count below copes when they do). The
    // range of columns a triangle covers is computed for the nudged points too.
    const double ox = 0.2718281828459045e-6 * g.dx, oy = 0.3183098861837907e-6 * g.dy;
    const int i0 = std::max(0, static_cast<int>(std::ceil((minx - g.x0 - ox) / g.dx)));
    const int i1 = std::min(g.nx - 1, static_cast<int>(std::floor((maxx - g.x0 - ox) / g.dx)));
    const int j0 = std::max(0, static_cast<int>(std::ceil((miny - g.y0 - oy) / g.dy)));
    const int j1 = std::min(g.ny - 1, static_cast<int>(std::floor((maxy - g.y0 - oy) / g.dy)));
    for (int j = j0; j <= j1; ++j) {
      const double py = g.y(j) + oy;
      for (int i = i0; i <= i1; ++i) {
        const double px = g.x(i) + ox;
        const double w0 = (b.x() - px) * (c.y() - py) - (c.x() - px) * (b.y() - py);
        const double w1 = (c.x() - px) * (a.y() - py) - (a.x() - px) * (c.y() - py);
        const double w2 = area - w0 - w1;
        const bool inside = area > 0 ? (w0 >= 0 && w1 >= 0 && w2 >= 0) : (w0 <= 0 && w1 <= 0 && w2 <= 0);
        if (!inside) continue;
        const double z = (w0 * a.z() + w1 * b.z() + w2 * c.z()) / area;
        // Outward normals: a triangle facing −z is where the column enters the solid.
        hits[static_cast<std::size_t>(j) * g.nx + i].push_back({z, area < 0 ? +1 : -1});
      }
    }
  }
  // Intervals by winding number rather than parity: a column that runs exactly through an
  // edge or vertex (float STL coordinates make that happen) meets it once per adjacent
  // triangle; such repeats are one crossing, found as equal depth with equal direction.
  img.intervals.resize(hits.size());
  for (std::size_t k = 0; k < hits.size(); ++k) {
    auto& h = hits[k];
    std::sort(h.begin(), h.end());
    int winding = 0;
    double start = 0, last_z = -std::numeric_limits<double>::infinity();
    int last_sign = 0;
    for (const auto& [z, sign] : h) {
      if (sign == last_sign && z - last_z <= 1e-9) continue;
      last_z = z;
      last_sign = sign;
      const int before = winding;
      winding += sign;
      if (before <= 0 && winding > 0) start = z;
      else if (before > 0 && winding <= 0) img.intervals[k].push_back({start, z});
    }
  }
  return img;
}

}  // namespace ff
