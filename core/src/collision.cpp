#include "fingerforge/collision.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <mutex>

#include "fingerforge/depth_image.hpp"

namespace ff {
namespace {

// Nearest-triangle queries on a uniform grid: each grid cell lists the triangles whose
// bounding box, grown by the query radius, overlaps it, nearest to the cell's centre first.
// A query point lies within half a cell diagonal r of the centre, so a triangle at distance
// d from the centre is at least d − r from the point: the walk stops at the first triangle
// that cannot beat the best found, and takes an exact distance only where the triangle's
// bounding box is nearer than that best. That is a handful of triangles out of dozens (an
// imprint finger's surface is fine-grained, and these lookups run per contact per step).
class GridNormals final : public SurfaceNormals {
 public:
  GridNormals(const TriMesh& mesh, double cell) {
    box_ = bounding_box(mesh);
    h_ = cell;
    for (int a = 0; a < 3; ++a) n_[a] = std::max(1, static_cast<int>(std::ceil((box_.size()[a] + 2 * h_) / h_)));
    origin_ = box_.min - Vec3::Constant(h_);
    cells_.resize(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2]);
    tris_.reserve(mesh.triangles.size());
    std::vector<std::vector<std::pair<double, int>>> by_distance(cells_.size());
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      const auto& tri = mesh.triangles[t];
      Tri T{mesh.vertices[tri[0]], mesh.vertices[tri[1]], mesh.vertices[tri[2]], Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
      const Vec3 n = (T.b - T.a).cross(T.c - T.a);
      T.n = n.norm() > 0 ? Vec3(n.normalized()) : Vec3::Zero();
      T.lo = T.a.cwiseMin(T.b).cwiseMin(T.c);
      T.hi = T.a.cwiseMax(T.b).cwiseMax(T.c);
      tris_.push_back(T);
      const Vec3 lo = T.lo - Vec3::Constant(h_), hi = T.hi + Vec3::Constant(h_);
      int i0[3], i1[3];
      for (int k = 0; k < 3; ++k) {
        i0[k] = std::clamp(static_cast<int>((lo[k] - origin_[k]) / h_), 0, n_[k] - 1);
        i1[k] = std::clamp(static_cast<int>((hi[k] - origin_[k]) / h_), 0, n_[k] - 1);
      }
      for (int i = i0[0]; i <= i1[0]; ++i)
        for (int j = i0[1]; j <= i1[1]; ++j)
          for (int k = i0[2]; k <= i1[2]; ++k) {
            const Vec3 centre = origin_ + h_ * Vec3(i + 0.5, j + 0.5, k + 0.5);
            const double d2 = (closest_on_triangle(centre, T.a, T.b, T.c) - centre).squaredNorm();
            by_distance[index(i, j, k)].emplace_back(d2, static_cast<int>(t));
          }
    }
    for (std::size_t c = 0; c < cells_.size(); ++c) {
      std::sort(by_distance[c].begin(), by_distance[c].end());
      cells_[c].reserve(by_distance[c].size());
      for (const auto& [d2, t] : by_distance[c]) cells_[c].push_back(Entry{std::nextafter(static_cast<float>(std::sqrt(d2)), 0.0f), t});
    }
  }

  bool normal_at(const Vec3& p, double max_dist, Vec3& n) const override {
    int c[3];
    for (int k = 0; k < 3; ++k) {
      c[k] = static_cast<int>(std::floor((p[k] - origin_[k]) / h_));
      if (c[k] < 0 || c[k] >= n_[k]) return false;
    }
    double best = max_dist * max_dist;
    int found = -1;
    const double r = 0.5 * std::sqrt(3.0) * h_;
    for (const auto& [d_centre, t] : cells_[index(c[0], c[1], c[2])]) {
      if (d_centre > r && (d_centre - r) * (d_centre - r) > best) break;
      const Tri& T = tris_[t];
      // squared distance to the triangle's bounding box: a lower bound of the exact one
      const double bound = (T.lo - p).cwiseMax(p - T.hi).cwiseMax(0.0).squaredNorm();
      if (bound > best) continue;
      const double d2 = (closest_on_triangle(p, T.a, T.b, T.c) - p).squaredNorm();
      // equally near triangles (the point is nearest to their shared edge): the lowest index
      // wins, so the answer does not depend on the order of the list
      if (d2 < best || (d2 == best && found >= 0 && t < found)) {
        best = d2;
        found = t;
      }
    }
    if (found < 0 || tris_[found].n.isZero()) return false;
    n = tris_[found].n;
    return true;
  }

 private:
  struct Tri {
    Vec3 a, b, c, n, lo, hi;
  };
  struct Entry {
    float d_centre;  // distance from the cell's centre (rounded down: the bound stays a bound)
    int t;
  };
  std::size_t index(int i, int j, int k) const { return (static_cast<std::size_t>(i) * n_[1] + j) * n_[2] + k; }
  // Closest point on a triangle (Ericson, Real-Time Collision Detection, 5.1.5).
  static Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return a;
    const Vec3 bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
    const Vec3 cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
    const double denom = 1 / (va + vb + vc);
    return a + ab * (vb * denom) + ac * (vc * denom);
  }

  std::vector<Tri> tris_;
  Aabb box_;
  Vec3 origin_;
  double h_;
  int n_[3];
  std::vector<std::vector<Entry>> cells_;
};

}  // namespace

CollisionGeometry decompose_into_boxes(const TriMesh& mesh, double cell_m) {
  CollisionGeometry out;
  out.cell_m = cell_m;
  const Aabb box = bounding_box(mesh);
  const Vec3 size = box.size();
  int n[3];
  double d[3];
  for (int a = 0; a < 3; ++a) {
    n[a] = std::max(1, static_cast<int>(std::lround(size[a] / cell_m)));
    d[a] = size[a] / n[a];
  }
  ColumnGrid grid{box.min.x() + 0.5 * d[0], box.min.y() + 0.5 * d[1], d[0], d[1], n[0], n[1]};
  const DepthImage img = layered_depth_image(mesh, grid);
  const int nx = n[0], ny = n[1], nz = n[2];
  auto idx = [&](int i, int j, int k) { return (static_cast<std::size_t>(i) * ny + j) * nz + k; };
  std::vector<char> filled(static_cast<std::size_t>(nx) * ny * nz, 0);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      for (const auto& [z0, z1] : img.at(i, j)) {
        // cells whose centre lies inside [z0, z1]
        const int k0 = std::max(0, static_cast<int>(std::ceil((z0 - box.min.z()) / d[2] - 0.5)));
        const int k1 = std::min(nz - 1, static_cast<int>(std::floor((z1 - box.min.z()) / d[2] - 0.5)));
        for (int k = k0; k <= k1; ++k) filled[idx(i, j, k)] = 1;
      }
  // Greedy merge: grow a run along z, then the run into a rectangle along y, then into a box
  // along x, taking only filled cells not yet in a box.
  auto free_cell = [&](int i, int j, int k) { return filled[idx(i, j, k)] == 1; };
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        if (!free_cell(i, j, k)) continue;
        int k1 = k;
        while (k1 + 1 < nz && free_cell(i, j, k1 + 1)) ++k1;
        auto row_free = [&](int ii, int jj) {
          for (int kk = k; kk <= k1; ++kk)
            if (!free_cell(ii, jj, kk)) return false;
          return true;
        };
        int j1 = j;
        while (j1 + 1 < ny && row_free(i, j1 + 1)) ++j1;
        int i1 = i;
        auto slab_free = [&](int ii) {
          for (int jj = j; jj <= j1; ++jj)
            if (!row_free(ii, jj)) return false;
          return true;
        };
        while (i1 + 1 < nx && slab_free(i1 + 1)) ++i1;
        for (int ii = i; ii <= i1; ++ii)
          for (int jj = j; jj <= j1; ++jj)
            for (int kk = k; kk <= k1; ++kk) filled[idx(ii, jj, kk)] = 2;
        BoxPart part;
        const Vec3 lo = box.min + Vec3(i * d[0], j * d[1], k * d[2]);
        const Vec3 hi = box.min + Vec3((i1 + 1) * d[0], (j1 + 1) * d[1], (k1 + 1) * d[2]);
        part.X_BP.translation() = 0.5 * (lo + hi);
        part.half_extents_m = 0.5 * (hi - lo);
        out.boxes.push_back(part);
      }
  // A single box is its own exact surface; anything else is a staircase that needs the mesh's
  // normals for contact directions.
  const double v_mesh = signed_volume(mesh);
  if (std::abs(total_volume(out) - v_mesh) > 1e-6 * std::abs(v_mesh)) out.normals = std::make_shared<GridNormals>(mesh, 2 * cell_m);
  return out;
}

double box_penetration(const Pose& X_WA, const Vec3& ha, const Pose& X_WB, const Vec3& hb) {
  const Mat3 A = X_WA.linear(), B = X_WB.linear();
  const Vec3 d = X_WB.translation() - X_WA.translation();
  double best = 1e300;
  auto test = [&](Vec3 axis) {
    const double len = axis.norm();
    if (len < 1e-12) return;  // parallel edges: their cross product is no axis
    axis /= len;
    const double ra = ha.x() * std::abs(A.col(0).dot(axis)) + ha.y() * std::abs(A.col(1).dot(axis)) + ha.z() * std::abs(A.col(2).dot(axis));
    const double rb = hb.x() * std::abs(B.col(0).dot(axis)) + hb.y() * std::abs(B.col(1).dot(axis)) + hb.z() * std::abs(B.col(2).dot(axis));
    best = std::min(best, ra + rb - std::abs(d.dot(axis)));
  };
  for (int i = 0; i < 3; ++i) {
    test(A.col(i));
    test(B.col(i));
    for (int j = 0; j < 3; ++j) test(A.col(i).cross(B.col(j)));
  }
  return best;
}

double max_penetration(const CollisionGeometry& a, const Pose& X_WA, const CollisionGeometry& b, const Pose& X_WB) {
  double worst = -1e300;
  for (const BoxPart& pa : a.boxes) {
    const Pose Xa = X_WA * pa.X_BP;
    for (const BoxPart& pb : b.boxes) {
      const Pose Xb = X_WB * pb.X_BP;
      // bounding-sphere rejection before the 15-axis test
      if ((Xa.translation() - Xb.translation()).norm() > pa.half_extents_m.norm() + pb.half_extents_m.norm()) continue;
      worst = std::max(worst, box_penetration(Xa, pa.half_extents_m, Xb, pb.half_extents_m));
    }
  }
  return worst;
}

double total_volume(const CollisionGeometry& g) {
  double v = 0;
  for (const auto& b : g.boxes) v += 8 * b.half_extents_m.prod();
  return v;
}

std::shared_ptr<const CollisionGeometry> cached_decomposition(const TriMesh& mesh, double cell_m) {
  // Key: a hash of the vertex and index data and the cell size. Collisions of a 64-bit FNV
  // hash between meshes of one run are not a practical concern.
  std::uint64_t h = 1469598103934665603ULL;
  auto mix = [&](const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= c[i];
      h *= 1099511628211ULL;
    }
  };
  mix(mesh.vertices.data(), mesh.vertices.size() * sizeof(Vec3));
  mix(mesh.triangles.data(), mesh.triangles.size() * sizeof(mesh.triangles[0]));
  mix(&cell_m, sizeof cell_m);
  // The cache holds a decomposition while anything uses it, and the few used last even when
  // nothing does: a design compiles a model per evaluation, so the object's and fixture's
  // decompositions are reused, while each evaluation's new fingers are freed with their model
  // (held for ever, 60 evaluations of imprint fingers kept most of a GiB).
  constexpr std::size_t kRecent = 8;
  static std::mutex m;
  static std::map<std::uint64_t, std::weak_ptr<const CollisionGeometry>> cache;
  static std::deque<std::shared_ptr<const CollisionGeometry>> recent;
  auto keep = [&](const std::shared_ptr<const CollisionGeometry>& g) {
    std::erase(recent, g);
    recent.push_front(g);
    if (recent.size() > kRecent) recent.pop_back();
  };
  {
    std::lock_guard<std::mutex> lock(m);
    if (auto it = cache.find(h); it != cache.end())
      if (auto g = it->second.lock()) {
        keep(g);
        return g;
      }
  }
  auto g = std::make_shared<const CollisionGeometry>(decompose_into_boxes(mesh, cell_m));
  std::lock_guard<std::mutex> lock(m);
  if (auto it = cache.find(h); it != cache.end())
    if (auto other = it->second.lock()) return other;  // another thread was first
  std::erase_if(cache, [](const auto& kv) { return kv.second.expired(); });
  cache[h] = g;
  keep(g);
  return g;
}

}  // namespace ff
