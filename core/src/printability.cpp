#include "fingerforge/printability.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <unordered_map>

#include "fingerforge/depth_image.hpp"

namespace ff {

bool PrintCheck::printable(double min_wall_required_m) const { return problems(min_wall_required_m).empty(); }

std::string PrintCheck::problems(double min_wall_required_m) const {
  std::ostringstream o;
  if (topology.open_edges) o << topology.open_edges << " open edges\n";
  if (topology.non_manifold_edges) o << topology.non_manifold_edges << " non-manifold edges\n";
  if (topology.misoriented_edges) o << topology.misoriented_edges << " inconsistently oriented edges\n";
  if (topology.degenerate_triangles) o << topology.degenerate_triangles << " degenerate triangles\n";
  if (self_intersections) o << self_intersections << " self-intersecting triangle pairs\n";
  if (volume_m3 <= 0) o << "normals point inwards (volume " << volume_m3 * 1e9 << " mm^3)\n";
  if (min_wall_m < min_wall_required_m)
    o << "thinnest wall " << min_wall_m * 1e3 << " mm is below the printable minimum " << min_wall_required_m * 1e3 << " mm\n";
  return o.str();
}

namespace {

// Does segment pq cross the interior of triangle abc? (Möller–Trumbore, strict.)
bool segment_hits_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 d = q - p;
  const Vec3 e1 = b - a, e2 = c - a;
  const Vec3 h = d.cross(e2);
  const double det = e1.dot(h);
  const double scale = e1.norm() * e2.norm() * d.norm();
  if (std::abs(det) <= 1e-12 * scale) return false;  // parallel or coplanar: not counted
  const double inv = 1.0 / det;
  const Vec3 s = p - a;
  const double u = s.dot(h) * inv;
  if (u <= 1e-9 || u >= 1 - 1e-9) return false;
  const Vec3 qv = s.cross(e1);
  const double v = d.dot(qv) * inv;
  if (v <= 1e-9 || u + v >= 1 - 1e-9) return false;
  const double t = e2.dot(qv) * inv;
  return t > 1e-9 && t < 1 - 1e-9;
}

bool triangles_cross(const TriMesh& m, const std::array<int, 3>& s, const std::array<int, 3>& t) {
  for (int k = 0; k < 3; ++k) {
    const Vec3& p = m.vertices[s[k]];
    const Vec3& q = m.vertices[s[(k + 1) % 3]];
    if (segment_hits_triangle(p, q, m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]])) return true;
    const Vec3& p2 = m.vertices[t[k]];
    const Vec3& q2 = m.vertices[t[(k + 1) % 3]];
    if (segment_hits_triangle(p2, q2, m.vertices[s[0]], m.vertices[s[1]], m.vertices[s[2]])) return true;
  }
  return false;
}

}  // namespace

std::size_t count_self_intersections(const TriMesh& input) {
  TriMesh m = input;
  weld(m);
  if (m.triangles.size() < 2) return 0;
  const Aabb box = bounding_box(m);
  // Grid cell about twice the mean triangle extent: few cells per triangle, few triangles per cell.
  double mean = 0;
  for (const auto& t : m.triangles) {
    Aabb b{m.vertices[t[0]], m.vertices[t[0]]};
    for (int k = 1; k < 3; ++k) {
      b.min = b.min.cwiseMin(m.vertices[t[k]]);
      b.max = b.max.cwiseMax(m.vertices[t[k]]);
    }
    mean += b.size().maxCoeff();
  }
  mean /= static_cast<double>(m.triangles.size());
  const double cell = std::max(2 * mean, box.size().maxCoeff() / 256 + 1e-12);
  auto key = [&](int i, int j, int k) { return (static_cast<long long>(i) * 73856093) ^ (static_cast<long long>(j) * 19349663) ^ (static_cast<long long>(k) * 83492791); };
  std::unordered_map<long long, std::vector<int>> cells;
  std::vector<std::array<int, 6>> range(m.triangles.size());
  for (std::size_t n = 0; n < m.triangles.size(); ++n) {
    const auto& t = m.triangles[n];
    Vec3 lo = m.vertices[t[0]], hi = lo;
    for (int k = 1; k < 3; ++k) {
      lo = lo.cwiseMin(m.vertices[t[k]]);
      hi = hi.cwiseMax(m.vertices[t[k]]);
    }
    auto& r = range[n];
    for (int a = 0; a < 3; ++a) {
      r[a] = static_cast<int>(std::floor((lo[a] - box.min[a]) / cell));
      r[a + 3] = static_cast<int>(std::floor((hi[a] - box.min[a]) / cell));
    }
    for (int i = r[0]; i <= r[3]; ++i)
      for (int j = r[1]; j <= r[4]; ++j)
        for (int k = r[2]; k <= r[5]; ++k) cells[key(i, j, k)].push_back(static_cast<int>(n));
  }
  std::size_t count = 0;
  std::vector<int> seen(m.triangles.size(), -1);
  for (std::size_t n = 0; n < m.triangles.size(); ++n) {
    const auto& s = m.triangles[n];
    const auto& r = range[n];
    for (int i = r[0]; i <= r[3]; ++i)
      for (int j = r[1]; j <= r[4]; ++j)
        for (int k = r[2]; k <= r[5]; ++k) {
          const auto it = cells.find(key(i, j, k));
          if (it == cells.end()) continue;
          for (int o : it->second) {
            if (o <= static_cast<int>(n) || seen[o] == static_cast<int>(n)) continue;
            seen[o] = static_cast<int>(n);
            const auto& t = m.triangles[o];
            bool shares = false;
            for (int a = 0; a < 3; ++a)
              for (int b = 0; b < 3; ++b) shares |= s[a] == t[b];
            if (!shares && triangles_cross(m, s, t)) ++count;
          }
        }
  }
  return count;
}

double min_wall_along_x(const TriMesh& mesh, double cell_m) {
  if (mesh.empty()) return 0;
  // View along x: image (u, v, depth) = (y, z, x), a proper rotation.
  TriMesh m = mesh;
  for (Vec3& p : m.vertices) p = Vec3(p.y(), p.z(), p.x());
  const Aabb b = bounding_box(m);
  ColumnGrid g;
  g.dx = g.dy = cell_m;
  g.nx = std::max(1, static_cast<int>(std::ceil(b.size().x() / cell_m)));
  g.ny = std::max(1, static_cast<int>(std::ceil(b.size().y() / cell_m)));
  g.x0 = b.center().x() - 0.5 * cell_m * (g.nx - 1);
  g.y0 = b.center().y() - 0.5 * cell_m * (g.ny - 1);
  const DepthImage img = layered_depth_image(m, g);
  double thinnest = std::numeric_limits<double>::infinity();
  for (int j = 1; j + 1 < g.ny; ++j)
    for (int i = 1; i + 1 < g.nx; ++i) {
      bool interior = true;
      for (int dj = -1; dj <= 1 && interior; ++dj)
        for (int di = -1; di <= 1 && interior; ++di) interior = !img.at(i + di, j + dj).empty();
      if (!interior) continue;
      for (const auto& [lo, hi] : img.at(i, j)) thinnest = std::min(thinnest, hi - lo);
    }
  // A finger too small to have interior columns: fall back to its extent along x.
  return std::isfinite(thinnest) ? thinnest : bounding_box(mesh).size().x();
}

PrintCheck check_printable(const TriMesh& mesh, double cell_m) {
  PrintCheck c;
  TriMesh m = mesh;
  const std::size_t dropped = weld(m);
  c.topology = analyze_topology(m);
  // Zero-area triangles vanish in the weld; slivers below 1e-6 mm² count as degenerate too.
  c.topology.degenerate_triangles = dropped;
  for (const auto& t : m.triangles)
    if ((m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm() < 2e-12)
      ++c.topology.degenerate_triangles;
  c.volume_m3 = signed_volume(m);
  c.self_intersections = count_self_intersections(m);
  c.min_wall_m = min_wall_along_x(m, cell_m);
  return c;
}

}  // namespace ff
