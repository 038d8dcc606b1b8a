#include "fingerforge/collision.hpp"

#include <cmath>
#include <map>
#include <mutex>

#include "fingerforge/depth_image.hpp"

namespace ff {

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
  return out;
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
  static std::mutex m;
  static std::map<std::uint64_t, std::shared_ptr<const CollisionGeometry>> cache;
  {
    std::lock_guard<std::mutex> lock(m);
    if (auto it = cache.find(h); it != cache.end()) return it->second;
  }
  auto g = std::make_shared<const CollisionGeometry>(decompose_into_boxes(mesh, cell_m));
  std::lock_guard<std::mutex> lock(m);
  return cache.emplace(h, g).first->second;
}

}  // namespace ff
