#include "fingerforge/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>
#include <unordered_map>

#include "fingerforge/sdk/error.hpp"

namespace ff {
namespace {

struct VecKey {
  double x, y, z;
  bool operator==(const VecKey&) const = default;
};
struct VecKeyHash {
  std::size_t operator()(const VecKey& k) const {
    const std::hash<double> h;
    std::size_t s = h(k.x);
    s ^= h(k.y) + 0x9e3779b97f4a7c15ULL + (s << 6) + (s >> 2);
    s ^= h(k.z) + 0x9e3779b97f4a7c15ULL + (s << 6) + (s >> 2);
    return s;
  }
};

}  // namespace

std::size_t weld(TriMesh& mesh) {
  // STL stores each triangle's corners separately; shared corners are bit-identical floats, so
  // exact matching reconnects the surface without merging distinct nearby vertices.
  std::unordered_map<VecKey, int, VecKeyHash> index;
  std::vector<Vec3> verts;
  std::vector<int> remap(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3& v = mesh.vertices[i];
    const VecKey k{v.x() + 0.0, v.y() + 0.0, v.z() + 0.0};  // +0.0 folds -0 into 0
    auto [it, inserted] = index.emplace(k, static_cast<int>(verts.size()));
    if (inserted) verts.push_back(v);
    remap[i] = it->second;
  }
  std::vector<std::array<int, 3>> tris;
  tris.reserve(mesh.triangles.size());
  std::size_t dropped = 0;
  for (const auto& t : mesh.triangles) {
    const std::array<int, 3> r{remap[t[0]], remap[t[1]], remap[t[2]]};
    if (r[0] == r[1] || r[1] == r[2] || r[0] == r[2]) {
      ++dropped;
      continue;
    }
    tris.push_back(r);
  }
  mesh.vertices = std::move(verts);
  mesh.triangles = std::move(tris);
  return dropped;
}

double surface_area(const TriMesh& mesh) {
  double a = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3& p0 = mesh.vertices[t[0]];
    a += 0.5 * (mesh.vertices[t[1]] - p0).cross(mesh.vertices[t[2]] - p0).norm();
  }
  return a;
}

double signed_volume(const TriMesh& mesh) {
  double v = 0;
  for (const auto& t : mesh.triangles)
    v += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]])) / 6.0;
  return v;
}

MeshTopology analyze_topology(const TriMesh& mesh) {
  MeshTopology topo;
  // For each undirected edge: how often it is used, and the balance of its directions
  // (+1 for a→b with a<b, −1 for b→a). A consistently oriented manifold edge has balance 0.
  struct Use {
    int count = 0;
    int balance = 0;
  };
  std::unordered_map<std::uint64_t, Use> edges;
  edges.reserve(mesh.triangles.size() * 2);
  for (const auto& t : mesh.triangles) {
    const Vec3 n = (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    if (n.squaredNorm() == 0.0) ++topo.degenerate_triangles;
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      const auto lo = static_cast<std::uint64_t>(std::min(a, b)), hi = static_cast<std::uint64_t>(std::max(a, b));
      Use& u = edges[(lo << 32) | hi];
      ++u.count;
      u.balance += (a < b) ? 1 : -1;
    }
  }
  topo.edges = edges.size();
  for (const auto& [key, u] : edges) {
    if (u.count == 1) ++topo.open_edges;
    else if (u.count > 2) ++topo.non_manifold_edges;
    else if (u.balance != 0) ++topo.misoriented_edges;
  }
  return topo;
}

MassProperties mass_properties(const TriMesh& mesh, double mass_kg) {
  // Integrate over signed tetrahedra (origin, a, b, c): volume, first and second moments.
  double vol = 0;
  Vec3 first = Vec3::Zero();
  Mat3 second = Mat3::Zero();  // ∫ x xᵀ dV
  for (const auto& t : mesh.triangles) {
    const Vec3& a = mesh.vertices[t[0]];
    const Vec3& b = mesh.vertices[t[1]];
    const Vec3& c = mesh.vertices[t[2]];
    const double v = a.dot(b.cross(c)) / 6.0;
    vol += v;
    first += v * (a + b + c) / 4.0;
    // ∫_tet x xᵀ = v/20 · (Σ p pᵀ + (Σp)(Σp)ᵀ) over the 4 corners with the origin at 0.
    const Vec3 s = a + b + c;
    second += v / 20.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  MassProperties mp;
  mp.volume_m3 = vol;
  mp.mass_kg = mass_kg;
  if (std::abs(vol) < 1e-18) return mp;
  mp.p_com = first / vol;
  const double rho = mass_kg / vol;
  const Mat3 second_com = second - vol * mp.p_com * mp.p_com.transpose();
  mp.I_com = rho * (second_com.trace() * Mat3::Identity() - second_com);
  return mp;
}

void append(TriMesh& a, const TriMesh& b) {
  const int offset = static_cast<int>(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (const auto& t : b.triangles) a.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
}

void flip(TriMesh& mesh) {
  for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
}

void require_solid(const TriMesh& mesh, const std::string& what) {
  if (mesh.empty()) throw InputError(what + ": the mesh has no triangles; a solid was expected");
  const MeshTopology topo = analyze_topology(mesh);
  if (!topo.closed()) {
    std::ostringstream os;
    os << what << ": the mesh is not closed (" << topo.open_edges << " open edges, " << topo.non_manifold_edges
       << " non-manifold edges); a closed 2-manifold solid was expected";
    throw InputError(os.str());
  }
  if (!topo.consistently_oriented()) {
    std::ostringstream os;
    os << what << ": the mesh's triangles are inconsistently oriented (" << topo.misoriented_edges
       << " edges); a consistently oriented solid was expected";
    throw InputError(os.str());
  }
  if (signed_volume(mesh) <= 0)
    throw InputError(what + ": the mesh's normals point inward (negative volume); outward normals were expected");
}

TriMesh make_box_mesh(const Vec3& h, const Pose& X) {
  TriMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back(X * Vec3((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z()));
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

TriMesh make_cylinder_mesh(double r, double length, int n, const Pose& X) {
  TriMesh m;
  const double h = length / 2;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    m.vertices.push_back(X * Vec3(r * std::cos(a), r * std::sin(a), -h));
    m.vertices.push_back(X * Vec3(r * std::cos(a), r * std::sin(a), h));
  }
  const int bottom = static_cast<int>(m.vertices.size());
  m.vertices.push_back(X * Vec3(0, 0, -h));
  m.vertices.push_back(X * Vec3(0, 0, h));
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    const int b0 = 2 * i, t0 = 2 * i + 1, b1 = 2 * j, t1 = 2 * j + 1;
    m.triangles.push_back({b0, b1, t1});
    m.triangles.push_back({b0, t1, t0});
    m.triangles.push_back({bottom, b1, b0});
    m.triangles.push_back({bottom + 1, t0, t1});
  }
  return m;
}

std::optional<double> line_triangle(const TriMesh& m, std::size_t i, const Vec3& p, const Vec3& d, double edge_tol) {
  const auto& t = m.triangles[i];
  const Vec3& a = m.vertices[t[0]];
  const Vec3 e1 = m.vertices[t[1]] - a, e2 = m.vertices[t[2]] - a;
  const Vec3 q = d.cross(e2);
  const double det = e1.dot(q);
  if (std::abs(det) < 1e-20) return std::nullopt;  // parallel to the triangle's plane
  const Vec3 s = p - a;
  const double u = s.dot(q) / det;
  if (u < -edge_tol || u > 1 + edge_tol) return std::nullopt;
  const Vec3 r = s.cross(e1);
  const double v = d.dot(r) / det;
  if (v < -edge_tol || u + v > 1 + edge_tol) return std::nullopt;
  return e2.dot(r) / det;
}

}  // namespace ff
