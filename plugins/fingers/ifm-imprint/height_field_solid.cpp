#include "height_field_solid.hpp"

#include <algorithm>
#include <cmath>

#include "fingerforge/sdk/fingers.hpp"

namespace ff::ifm {

HeightFieldSolid base_height_field(const FingerShape& shape, double cell_m) {
  HeightFieldSolid h;
  h.ny = std::max(2, static_cast<int>(std::ceil(shape.width_m / cell_m - 1e-9)) + 1);
  h.nz = std::max(2, static_cast<int>(std::ceil(shape.length_m / cell_m - 1e-9)) + 1);
  h.dy = shape.width_m / (h.ny - 1);
  h.dz = shape.length_m / (h.nz - 1);
  h.y0 = -shape.width_m / 2;
  h.z0 = -shape.length_m;
  h.front.assign(static_cast<std::size_t>(h.ny) * h.nz, 0.0);
  h.back.assign(h.front.size(), -shape.thickness_m);
  if (shape.kind == FingerShape::Kind::Round) {
    const double r = shape.thickness_m / 2;
    for (int j = 0; j < h.ny; ++j) {
      // The rim nodes lie exactly on the circle's extreme y, where front and back meet.
      const double y = (j == 0 || j == h.ny - 1) ? r : h.y(j);
      const double half = std::sqrt(std::max(0.0, r * r - y * y));
      for (int k = 0; k < h.nz; ++k) {
        h.front[h.index(j, k)] = -r + half;
        h.back[h.index(j, k)] = -r - half;
      }
    }
  }
  return h;
}

DepthImage columns_along_x(const FingerHost& host, const TriMesh& mesh_F, const HeightFieldSolid& h, int margin) {
  // the depth image's viewing axis is its z: view the mesh as (y, z, x)
  TriMesh m = mesh_F;
  for (Vec3& p : m.vertices) p = Vec3(p.y(), p.z(), p.x());
  ColumnGrid g;
  g.dx = h.dy;
  g.dy = h.dz;
  g.nx = h.ny + 2 * margin;
  g.ny = h.nz + 2 * margin;
  g.x0 = h.y0 - margin * h.dy;
  g.y0 = h.z0 - margin * h.dz;
  return host.layered_depth_image(m, g);
}

HeightFieldSolid height_field_of_mesh(const FingerHost& host, const TriMesh& finger_F, double cell_m) {
  const Aabb b = bounding_box(finger_F);
  HeightFieldSolid h;
  // Nodes `cell_m` apart, the first and last beyond the outline (empty). The grid is offset from
  // the outline by a fraction of a node so that no node line lies in one of the mesh's own
  // axis-aligned faces (a block's side, the tip plane): the imprint's solid is later intersected
  // with the mesh, and faces that coincide only make slivers there.
  const double offset = 0.63 * cell_m;
  h.dy = h.dz = cell_m;
  h.ny = static_cast<int>(std::floor((b.size().y() + offset) / cell_m)) + 2;  // the last node past the outline
  h.nz = static_cast<int>(std::floor((b.size().z() + offset) / cell_m)) + 2;
  h.y0 = b.min.y() - offset;
  h.z0 = b.min.z() - offset;
  const DepthImage image = columns_along_x(host, finger_F, h, 0);
  const std::size_t n_nodes = static_cast<std::size_t>(h.ny) * h.nz;
  h.front.assign(n_nodes, 0.0);
  h.back.assign(n_nodes, 0.0);
  h.material.assign(n_nodes, 0);
  // Empty nodes take the extent of the nearest node with material (breadth first from all of
  // them at once, over the four neighbours).
  std::vector<int> queue;
  for (int k = 0; k < h.nz; ++k)
    for (int j = 0; j < h.ny; ++j) {
      const auto& in = image.at(j, k);
      if (in.empty()) continue;
      const int n = h.index(j, k);
      h.front[n] = in.back().second;
      h.back[n] = in.front().first;
      h.material[n] = 1;
      queue.push_back(n);
    }
  if (queue.empty()) throw InvalidDesign("the finger's mesh has no material on any line along its closing axis");
  std::vector<char> reached = h.material;
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const int n = queue[q], j = n % h.ny, k = n / h.ny;
    const int next[4][2] = {{j - 1, k}, {j + 1, k}, {j, k - 1}, {j, k + 1}};
    for (const auto& [jj, kk] : next) {
      if (jj < 0 || kk < 0 || jj >= h.ny || kk >= h.nz || reached[h.index(jj, kk)]) continue;
      const int m2 = h.index(jj, kk);
      reached[m2] = 1;
      h.front[m2] = h.front[n];
      h.back[m2] = h.back[n];
      queue.push_back(m2);
    }
  }
  return h;
}

namespace {

struct Builder {
  TriMesh mesh;
  // Adds triangle (a, b, c) facing `outward`; drops it when two corners are one vertex.
  void tri(int a, int b, int c, const Vec3& outward) {
    if (a == b || b == c || a == c) return;
    const Vec3 n = (mesh.vertices[b] - mesh.vertices[a]).cross(mesh.vertices[c] - mesh.vertices[a]);
    if (n.dot(outward) < 0) std::swap(b, c);
    mesh.triangles.push_back({a, b, c});
  }
  void quad(int a, int b, int c, int d, const Vec3& outward) {
    tri(a, b, c, outward);
    tri(a, c, d, outward);
  }
};

}  // namespace

TriMesh mesh_height_field_solid(const HeightFieldSolid& h) {
  Builder b;
  std::vector<int> top(h.front.size()), bottom(h.front.size());
  for (int k = 0; k < h.nz; ++k)
    for (int j = 0; j < h.ny; ++j) {
      const int n = h.index(j, k);
      top[n] = static_cast<int>(b.mesh.vertices.size());
      b.mesh.vertices.emplace_back(h.front[n], h.y(j), h.z(k));
      if (h.on_rim(j, k) && h.front[n] == h.back[n]) {
        bottom[n] = top[n];
      } else {
        bottom[n] = static_cast<int>(b.mesh.vertices.size());
        b.mesh.vertices.emplace_back(h.back[n], h.y(j), h.z(k));
      }
    }
  const Vec3 px(1, 0, 0), nx(-1, 0, 0);
  for (int k = 0; k + 1 < h.nz; ++k)
    for (int j = 0; j + 1 < h.ny; ++j) {
      const int n00 = h.index(j, k), n10 = h.index(j + 1, k), n11 = h.index(j + 1, k + 1), n01 = h.index(j, k + 1);
      b.quad(top[n00], top[n10], top[n11], top[n01], px);
      b.quad(bottom[n00], bottom[n10], bottom[n11], bottom[n01], nx);
    }
  // The four side walls, each a strip between the front and back polylines of one rim.
  auto wall = [&](int n0, int n1, const Vec3& outward) { b.quad(top[n0], top[n1], bottom[n1], bottom[n0], outward); };
  for (int k = 0; k + 1 < h.nz; ++k) {
    wall(h.index(0, k), h.index(0, k + 1), Vec3(0, -1, 0));
    wall(h.index(h.ny - 1, k), h.index(h.ny - 1, k + 1), Vec3(0, 1, 0));
  }
  for (int j = 0; j + 1 < h.ny; ++j) {
    wall(h.index(j, 0), h.index(j + 1, 0), Vec3(0, 0, -1));
    wall(h.index(j, h.nz - 1), h.index(j + 1, h.nz - 1), Vec3(0, 0, 1));
  }
  return std::move(b.mesh);
}

}  // namespace ff::ifm
