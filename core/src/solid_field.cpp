// Signed distance fields and surface samples of solids (see solid_field.hpp). The only file
// that includes OpenVDB: its headers are heavy, and nothing else needs its types.
#include "fingerforge/solid_field.hpp"
#include "fingerforge/content_hash.hpp"

#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/MeshToVolume.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <map>
#include <mutex>
#include <limits>

#include "fingerforge/sdk/error.hpp"

namespace ff {

// The fine grid's leaves (8³ voxels each) in a dense table over the box of its leaf nodes, so
// that a voxel's leaf is one array read away. OpenVDB's accessor caches the last node of each
// level it visited, but a probe outside them walks root → internal → internal → leaf, and the
// samples of a contact patch hop between leaves. Values are read from the same leaf buffers,
// so every probe returns exactly what the accessor would.
class LeafTable {
 public:
  using Leaf = openvdb::FloatGrid::TreeType::LeafNodeType;
  static constexpr int kDim = static_cast<int>(Leaf::DIM);
  static constexpr int kLog2 = static_cast<int>(Leaf::LOG2DIM);

  void build(const openvdb::FloatGrid& grid) {
    std::vector<const Leaf*> all;
    for (auto it = grid.tree().cbeginLeaf(); it; ++it) all.push_back(&*it);
    if (all.empty()) return;
    openvdb::Coord lo = all.front()->origin(), hi = lo;
    for (const Leaf* l : all) {
      lo.minComponent(l->origin());
      hi.maxComponent(l->origin());
    }
    origin_ = lo;
    for (int a = 0; a < 3; ++a) n_[a] = (hi[a] - lo[a]) / kDim + 1;
    // Each leaf's voxel buffer, read once here: the grid is built in memory and never changed
    // after, so the buffer stays where it is (LeafBuffer::data() checks for out-of-core
    // loading at every call, and is not inlined).
    data_.assign(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2], nullptr);
    for (const Leaf* l : all) data_[slot(l->origin())] = l->buffer().data();
    // where the tree has no leaf its value is a tile's (or the background), one value over the
    // leaf's whole block: read through the accessor once, here
    tile_.assign(data_.size(), 0.0f);
    auto acc = grid.getConstAccessor();
    for (int i = 0; i < n_[0]; ++i)
      for (int j = 0; j < n_[1]; ++j)
        for (int k = 0; k < n_[2]; ++k) {
          const openvdb::Coord c = origin_.offsetBy(i * kDim, j * kDim, k * kDim);
          const std::size_t s = slot(c);
          if (!data_[s]) tile_[s] = acc.getValue(c);
        }
  }
  // Voxel c's value if c lies in the table's box (from its leaf, or its block's tile value).
  bool value(const openvdb::Coord& c, float& v) const {
    const std::size_t s = slot(c);
    if (s == kOutside) return false;
    const float* d = data_[s];
    v = d ? d[Leaf::coordToOffset(c)] : tile_[s];
    return true;
  }
  // The 8 voxel values of the cell whose lowest corner is voxel c, v[i][j][k] at c + (i, j, k),
  // when all 8 lie in the table's box: per axis the cell's two voxels lie in one leaf or in two
  // neighbouring ones, so the (up to 8) leaves come from two indices per axis.
  bool cell(const openvdb::Coord& c, double v[2][2][2]) const {
    if (cell_in_one_leaf(c, v)) return true;
    int leaf[3][2], local[3][2];
    for (int a = 0; a < 3; ++a) {
      const int x = c[a] - origin_[a];
      if (x < 0 || ((x + 1) >> kLog2) >= n_[a]) return false;
      leaf[a][0] = x >> kLog2;
      local[a][0] = x & (kDim - 1);
      leaf[a][1] = (x + 1) >> kLog2;
      local[a][1] = (x + 1) & (kDim - 1);
    }
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) {
        const std::size_t row = (static_cast<std::size_t>(leaf[0][i]) * n_[1] + leaf[1][j]) * n_[2];
        const int ij = (local[0][i] << (2 * kLog2)) | (local[1][j] << kLog2);
        for (int k = 0; k < 2; ++k) {
          const std::size_t s = row + leaf[2][k];
          const float* d = data_[s];
          v[i][j][k] = d ? d[ij | local[2][k]] : tile_[s];
        }
      }
    return true;
  }
  // cell() where the cell lies inside one block (two thirds of the probes): one slot, and the
  // 8 voxels at fixed offsets in its leaf's buffer (z fastest, then y, then x).
  bool cell_in_one_leaf(const openvdb::Coord& c, double v[2][2][2]) const {
    const int x = c.x() - origin_.x(), y = c.y() - origin_.y(), z = c.z() - origin_.z();
    constexpr int kLast = kDim - 1;
    if (x < 0 || y < 0 || z < 0 || (x & kLast) == kLast || (y & kLast) == kLast || (z & kLast) == kLast) return false;
    const int li = x >> kLog2, lj = y >> kLog2, lk = z >> kLog2;
    if (li >= n_[0] || lj >= n_[1] || lk >= n_[2]) return false;
    const std::size_t s = (static_cast<std::size_t>(li) * n_[1] + lj) * n_[2] + lk;
    const float* d = data_[s];
    if (!d) {
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) v[i][j][0] = v[i][j][1] = tile_[s];
      return true;
    }
    const float* o = d + (((x & kLast) << (2 * kLog2)) | ((y & kLast) << kLog2) | (z & kLast));
    constexpr int kY = kDim, kX = kDim * kDim;
    v[0][0][0] = o[0], v[0][0][1] = o[1], v[0][1][0] = o[kY], v[0][1][1] = o[kY + 1];
    v[1][0][0] = o[kX], v[1][0][1] = o[kX + 1], v[1][1][0] = o[kX + kY], v[1][1][1] = o[kX + kY + 1];
    return true;
  }
  std::size_t memory_bytes() const { return data_.size() * (sizeof(const float*) + sizeof(float)); }

 private:
  static constexpr std::size_t kOutside = static_cast<std::size_t>(-1);
  // The table slot of the leaf that holds voxel c, kOutside beyond the table's box.
  std::size_t slot(const openvdb::Coord& c) const {
    const int i = c.x() - origin_.x(), j = c.y() - origin_.y(), k = c.z() - origin_.z();
    if (i < 0 || j < 0 || k < 0) return kOutside;
    const int li = i / kDim, lj = j / kDim, lk = k / kDim;
    if (li >= n_[0] || lj >= n_[1] || lk >= n_[2]) return kOutside;
    return (static_cast<std::size_t>(li) * n_[1] + lj) * n_[2] + lk;
  }
  openvdb::Coord origin_;  // the lowest leaf origin (voxels)
  int n_[3] = {0, 0, 0};   // leaves per axis
  std::vector<const float*> data_;  // per slot: its leaf's voxels (coordToOffset order), or null
  std::vector<float> tile_;         // per slot without a leaf: the tree's value there
};

struct SolidField::Grids {
  openvdb::FloatGrid::Ptr fine;
  LeafTable leaves;
  double voxel = 0;
};

// ⌊x⌋ for |x| < 2³¹ (voxel indices: 400 km at 0.2 mm), without std::floor's generic code
// (x86-64 without SSE4.1 has no rounding instruction): truncate, then step down below zero.
namespace {
int floor_int(double x) {
  const int t = static_cast<int>(x);
  return t - (x < static_cast<double>(t));
}
}  // namespace

struct SolidField::Probe::Impl {
  explicit Impl(const SolidField& f)
      : acc(f.grids_->fine->getConstAccessor()), leaves(f.grids_->leaves), inv_voxel(1.0 / f.grids_->voxel), voxel(f.grids_->voxel) {}
  openvdb::FloatGrid::ConstAccessor acc;
  const LeafTable& leaves;
  double inv_voxel, voxel;
  // One voxel's value: from its leaf's buffer, or through the accessor where there is no leaf.
  float getValue(const openvdb::Coord& c) const {
    float v;
    if (leaves.value(c, v)) return v;
    return acc.getValue(c);
  }
  // OpenVDB's own trilinear sampler (it takes any object with getValue(Coord)): the same
  // arithmetic on the same values as sampling the grid through its accessor. It asks for the
  // cell's 8 voxels one by one; they are read here in one go (corners) and handed to it from
  // a view of that cell.
  double sample(const Vec3& p) const {
    const openvdb::Vec3R ijk(p.x() * inv_voxel, p.y() * inv_voxel, p.z() * inv_voxel);
    CellView cell;
    cell.origin = openvdb::Coord(openvdb::math::Floor(ijk[0]), openvdb::math::Floor(ijk[1]), openvdb::math::Floor(ijk[2]));
    double v8[2][2][2];
    corners(cell.origin, v8);
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        for (int k = 0; k < 2; ++k) cell.v[i][j][k] = static_cast<float>(v8[i][j][k]);  // voxels are floats: exact
    return openvdb::tools::BoxSampler::sample(cell, ijk);
  }
  double sample_through_grid(const Vec3& p) const {
    const openvdb::Vec3R ijk(p.x() * inv_voxel, p.y() * inv_voxel, p.z() * inv_voxel);
    return openvdb::tools::BoxSampler::sample(acc, ijk);
  }
  // One cell's 8 voxels as the sampler reads a tree (it asks only for these).
  struct CellView {
    using ValueType = float;
    openvdb::Coord origin;
    float v[2][2][2];
    float getValue(const openvdb::Coord& c) const { return v[c.x() - origin.x()][c.y() - origin.y()][c.z() - origin.z()]; }
  };
  // The 8 voxel values of the cell at c: from the leaf table, or through the accessor where the
  // cell reaches beyond the table's box.
  void corners(const openvdb::Coord& c, double v[2][2][2]) const {
    if (leaves.cell(c, v)) return;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        for (int k = 0; k < 2; ++k) v[i][j][k] = getValue(c.offsetBy(i, j, k));
  }
  // The trilinear interpolant from the 8 voxels of p's cell; the cell is kept for
  // cell_gradient(), which most probes (a sample found outside) never ask for.
  double sample_cell(const Vec3& p) {
    const Vec3 q = p * inv_voxel;
    const openvdb::Coord c(floor_int(q.x()), floor_int(q.y()), floor_int(q.z()));
    fx = q.x() - c.x();
    fy = q.y() - c.y();
    fz = q.z() - c.z();
    corners(c, v);
    double yz[2][2];  // interpolated along x, indexed by y, z
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) yz[a][b] = lerp(v[0][a][b], v[1][a][b], fx);
    return lerp(lerp(yz[0][0], yz[1][0], fy), lerp(yz[0][1], yz[1][1], fy), fz);
  }
  // The gradient of the interpolant within the cell of the last sample_cell.
  Vec3 cell_gradient() const {
    Vec3 g;
    g.x() = lerp(lerp(v[1][0][0] - v[0][0][0], v[1][1][0] - v[0][1][0], fy), lerp(v[1][0][1] - v[0][0][1], v[1][1][1] - v[0][1][1], fy), fz);
    g.y() = lerp(lerp(v[0][1][0] - v[0][0][0], v[1][1][0] - v[1][0][0], fx), lerp(v[0][1][1] - v[0][0][1], v[1][1][1] - v[1][0][1], fx), fz);
    g.z() = lerp(lerp(v[0][0][1] - v[0][0][0], v[1][0][1] - v[1][0][0], fx), lerp(v[0][1][1] - v[0][1][0], v[1][1][1] - v[1][1][0], fx), fy);
    return g * inv_voxel;
  }
  static double lerp(double a, double b, double t) { return a + (b - a) * t; }
  double v[2][2][2] = {};  // the last sampled cell's voxels
  double fx = 0, fy = 0, fz = 0;  // and the point's place in it
};

SolidField::Probe::Probe(const SolidField& f) : impl_(std::make_unique<Impl>(f)) {}
SolidField::Probe::~Probe() = default;
SolidField::Probe::Probe(Probe&&) noexcept = default;
double SolidField::Probe::phi(const Vec3& p) { return impl_->sample(p); }
double SolidField::Probe::phi_cell(const Vec3& p) { return impl_->sample_cell(p); }
double SolidField::Probe::phi_through_grid(const Vec3& p) { return impl_->sample_through_grid(p); }
Vec3 SolidField::Probe::cell_gradient() const { return impl_->cell_gradient(); }
Vec3 SolidField::Probe::gradient(const Vec3& p) {
  const double h = impl_->voxel;
  Vec3 g;
  for (int a = 0; a < 3; ++a) {
    Vec3 d = Vec3::Zero();
    d[a] = h;
    g[a] = (impl_->sample(p + d) - impl_->sample(p - d)) / (2 * h);
  }
  return g;
}

SolidField::~SolidField() = default;

namespace {

void init_openvdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

openvdb::FloatGrid::Ptr level_set(const TriMesh& mesh, double voxel, double exterior_voxels, double interior_voxels) {
  std::vector<openvdb::Vec3s> points;
  points.reserve(mesh.vertices.size());
  // OpenVDB takes the points in index space through the transform; it works in float, which at
  // the size of a gripper's parts (< 1 m) keeps ~0.1 µm.
  for (const Vec3& v : mesh.vertices) points.emplace_back(v.x(), v.y(), v.z());
  std::vector<openvdb::Vec3I> tris;
  tris.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) tris.emplace_back(t[0], t[1], t[2]);
  const std::vector<openvdb::Vec4I> quads;
  const auto xform = openvdb::math::Transform::createLinearTransform(voxel);
  return openvdb::tools::meshToSignedDistanceField<openvdb::FloatGrid>(*xform, points, tris, quads,
                                                                         static_cast<float>(exterior_voxels),
                                                                         static_cast<float>(interior_voxels));
}

// Points on each triangle on a square grid of the given spacing in the triangle's plane, aligned
// with its longest edge, each standing for an equal share of its area (a triangle narrower than
// the grid gets its centroid). Deterministic; the density is 1/spacing² on every face whatever
// the triangulation, and a sample carries its face's normal.
std::vector<SurfaceSample> surface_samples(const TriMesh& mesh, double spacing) {
  std::vector<SurfaceSample> out;
  std::vector<Vec3> pts;
  for (const auto& t : mesh.triangles) {
    Vec3 v[3] = {mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]};
    const Vec3 cr = (v[1] - v[0]).cross(v[2] - v[0]);
    const double area = 0.5 * cr.norm();
    if (!(area > 0)) continue;
    const Vec3 n = cr.normalized();
    // rotate the corners so that v0 → v1 is the longest edge
    int e = 0;
    double longest = -1;
    for (int i = 0; i < 3; ++i)
      if ((v[(i + 1) % 3] - v[i]).norm() > longest) {
        longest = (v[(i + 1) % 3] - v[i]).norm();
        e = i;
      }
    const Vec3 a = v[e], b = v[(e + 1) % 3], c = v[(e + 2) % 3];
    const Vec3 u = (b - a).normalized(), w = n.cross(u);  // w points from ab towards c
    const double L = (b - a).norm(), H = (c - a).dot(w), cu = (c - a).dot(u);
    pts.clear();
    const int nu = std::max(1, static_cast<int>(std::ceil(L / spacing - 1e-9)));
    const int nw = std::max(1, static_cast<int>(std::ceil(H / spacing - 1e-9)));
    const double du = L / nu, dw = H / nw;
    for (int j = 0; j < nw; ++j) {
      const double y = (j + 0.5) * dw;
      // the triangle's extent along u at height y: from a–c to b–c
      const double x0 = cu * y / H, x1 = L + (cu - L) * y / H;
      for (int i = 0; i < nu; ++i) {
        const double x = (i + 0.5) * du;
        if (x >= x0 && x <= x1) pts.push_back(a + x * u + y * w);
      }
    }
    if (pts.empty()) pts.push_back((a + b + c) / 3);
    const double share = area / static_cast<double>(pts.size());
    for (const Vec3& p : pts) out.push_back({p, n, share});
  }
  return out;
}

// Merges samples so that their density is that of the spacing whatever the triangulation of
// a flat region: a finely tessellated face (an imprint's half-millimetre cells, a subdivided
// box) gets one sample per triangle above, several per spacing², and so several times the
// probes and contact points of the same face meshed coarsely. The samples that stand for less
// than half a spacing² (those of small triangles; a large face's grid keeps its regular
// pattern) are bucketed in cubes of the spacing; within a cube, those whose normals agree
// within 0.5° (coplanar faces) become one sample carrying their summed area, at the member
// nearest their area-weighted mean, with its face normal. Curved surfaces, whose facets turn
// by more, keep a sample per facet: the deepest point of a sphere pressed on a plane has to be
// found within a tenth of a millimetre for its normal to be within 0.5° (r = 10 mm). Buckets
// and groups are visited in the order of their first member: the result is deterministic.
std::vector<SurfaceSample> merge_samples(const std::vector<SurfaceSample>& raw, double spacing) {
  struct Group {
    std::vector<int> members;
  };
  std::map<std::array<long, 3>, std::vector<int>> bucket_groups;  // cube → its groups
  std::vector<Group> groups;
  const double cos_coplanar = std::cos(0.5 * 3.14159265358979323846 / 180);
  std::vector<SurfaceSample> out;
  for (int i = 0; i < static_cast<int>(raw.size()); ++i) {
    if (raw[i].area_m2 >= 0.5 * spacing * spacing) {
      out.push_back(raw[i]);
      continue;
    }
    const Vec3& p = raw[i].p_B;
    const std::array<long, 3> cube{std::lround(std::floor(p.x() / spacing)), std::lround(std::floor(p.y() / spacing)),
                                   std::lround(std::floor(p.z() / spacing))};
    std::vector<int>& in_cube = bucket_groups[cube];
    int g = -1;
    for (int c : in_cube)
      if (raw[groups[c].members.front()].n_B.dot(raw[i].n_B) >= cos_coplanar) {
        g = c;
        break;
      }
    if (g < 0) {
      g = static_cast<int>(groups.size());
      groups.emplace_back();
      in_cube.push_back(g);
    }
    groups[g].members.push_back(i);
  }
  for (const Group& g : groups) {
    double area = 0;
    Vec3 mean = Vec3::Zero();
    for (int i : g.members) {
      area += raw[i].area_m2;
      mean += raw[i].area_m2 * raw[i].p_B;
    }
    mean /= area;
    int best = g.members.front();
    for (int i : g.members)
      if ((raw[i].p_B - mean).squaredNorm() < (raw[best].p_B - mean).squaredNorm()) best = i;
    out.push_back({raw[best].p_B, raw[best].n_B, area});
  }
  return out;
}

// Marks the samples within `band` of a sharp edge: an edge whose two faces' normals differ by
// more than 30°. Edges are bucketed on a grid of cell `band`, so each sample looks at the
// edges of its 27 neighbouring cells only.
void mark_edge_samples(const TriMesh& mesh, double band, std::vector<SurfaceSample>& samples) {
  std::map<std::pair<int, int>, std::vector<Vec3>> faces;  // undirected edge → its faces' normals
  for (const auto& t : mesh.triangles) {
    const Vec3 cr = (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    if (!(cr.norm() > 0)) continue;
    for (int i = 0; i < 3; ++i) {
      const int a = t[i], b = t[(i + 1) % 3];
      faces[{std::min(a, b), std::max(a, b)}].push_back(cr.normalized());
    }
  }
  const double cos30 = std::cos(30.0 * 3.14159265358979323846 / 180);
  std::vector<std::pair<Vec3, Vec3>> sharp;
  for (const auto& [e, n] : faces)
    if (n.size() != 2 || n[0].dot(n[1]) < cos30) sharp.emplace_back(mesh.vertices[e.first], mesh.vertices[e.second]);
  if (sharp.empty()) return;
  auto cell = [band](const Vec3& p) {
    return std::array<long, 3>{std::lround(std::floor(p.x() / band)), std::lround(std::floor(p.y() / band)), std::lround(std::floor(p.z() / band))};
  };
  std::map<std::array<long, 3>, std::vector<int>> grid;
  for (int i = 0; i < static_cast<int>(sharp.size()); ++i) {
    const auto& [a, b] = sharp[i];
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / band)));
    for (int k = 0; k <= steps; ++k) {
      auto& list = grid[cell(a + (b - a) * (static_cast<double>(k) / steps))];
      if (list.empty() || list.back() != i) list.push_back(i);
    }
  }
  for (SurfaceSample& smp : samples) {
    const auto c = cell(smp.p_B);
    for (int dx = -1; dx <= 1 && !smp.near_edge; ++dx)
      for (int dy = -1; dy <= 1 && !smp.near_edge; ++dy)
        for (int dz = -1; dz <= 1 && !smp.near_edge; ++dz) {
          const auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == grid.end()) continue;
          for (int i : it->second) {
            const auto& [a, b] = sharp[i];
            const double t = std::clamp((smp.p_B - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
            if ((a + t * (b - a) - smp.p_B).norm() <= band) {
              smp.near_edge = true;
              break;
            }
          }
        }
  }
}

// Sphere tree by median splits along the longest axis; leaves of at most kLeaf samples.
// Samples are reordered into leaf order, so that a leaf's queries walk one region of the field
// (OpenVDB's accessor then hits its cached leaf).
constexpr int kLeaf = 8;
int build_tree(std::vector<SurfaceSample>& s, int begin, int end, std::vector<SampleNode>& nodes) {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (int i = begin; i < end; ++i) {
    lo = lo.cwiseMin(s[i].p_B);
    hi = hi.cwiseMax(s[i].p_B);
  }
  const Vec3 c = 0.5 * (lo + hi);
  double r = 0;
  for (int i = begin; i < end; ++i) r = std::max(r, (s[i].p_B - c).norm());
  const int id = static_cast<int>(nodes.size());
  nodes.push_back({c, r, begin, end});
  if (end - begin <= kLeaf) return id;
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const int mid = begin + (end - begin) / 2;
  std::nth_element(s.begin() + begin, s.begin() + mid, s.begin() + end, [axis](const SurfaceSample& x, const SurfaceSample& y) {
    if (x.p_B[axis] != y.p_B[axis]) return x.p_B[axis] < y.p_B[axis];
    return std::lexicographical_compare(x.p_B.data(), x.p_B.data() + 3, y.p_B.data(), y.p_B.data() + 3);
  });
  const int l = build_tree(s, begin, mid, nodes);
  const int rr = build_tree(s, mid, end, nodes);
  nodes[id].left = l;
  nodes[id].right = rr;
  return id;
}

}  // namespace

std::shared_ptr<const SolidField> SolidField::build(const TriMesh& mesh, const FieldSettings& set) {
  if (mesh.empty()) throw InputError("contact geometry: the mesh is empty");
  init_openvdb();
  std::shared_ptr<SolidField> f(new SolidField());
  f->settings_ = set;
  f->bounds_ = bounding_box(mesh);
  f->grids_ = std::make_unique<Grids>();
  f->grids_->voxel = set.voxel_m;
  f->grids_->fine = level_set(mesh, set.voxel_m, 3.0, std::max(3.0, set.interior_band_m / set.voxel_m));
  f->grids_->leaves.build(*f->grids_->fine);

  // The coarse bound: a wide-band field at h ≥ 1 mm, copied into a dense array over the box
  // grown by the band. φ is 1-Lipschitz, so φ(p) ≥ φ(centre of p's cell) − h (≥ the half
  // diagonal √3/2·h); beyond the band the background (the band's width) is itself a bound.
  const double h = std::max(0.001, 4 * set.voxel_m);
  const int band_cells = 6;
  const openvdb::FloatGrid::Ptr coarse = level_set(mesh, h, band_cells + 2, 2.0);
  f->coarse_h_ = h;
  f->coarse_inv_h_ = 1.0 / h;
  const Vec3 pad = Vec3::Constant(band_cells * h);
  f->coarse_origin_ = f->bounds_.min - pad;
  for (int a = 0; a < 3; ++a)
    f->coarse_n_[a] = std::max(1, static_cast<int>(std::ceil((f->bounds_.size()[a] + 2 * pad[a]) / h)));
  f->coarse_.resize(static_cast<std::size_t>(f->coarse_n_[0]) * f->coarse_n_[1] * f->coarse_n_[2]);
  auto acc = coarse->getConstAccessor();
  const double inside_background = 0.999 * 2.0 * h;  // the interior band: 2 voxels
  std::size_t idx = 0;
  for (int i = 0; i < f->coarse_n_[0]; ++i)
    for (int j = 0; j < f->coarse_n_[1]; ++j)
      for (int k = 0; k < f->coarse_n_[2]; ++k) {
        const Vec3 p = f->coarse_origin_ + h * Vec3(i + 0.5, j + 0.5, k + 0.5);
        const double v = openvdb::tools::BoxSampler::sample(acc, openvdb::Vec3R(p.x() / h, p.y() / h, p.z() / h));
        // trilinear between exact voxel values is within h of φ too; take one more h of margin.
        // Deeper inside than the band the grid holds −background, which bounds nothing.
        f->coarse_[idx++] = v <= -inside_background ? -std::numeric_limits<float>::infinity() : static_cast<float>(v - h);
      }

  f->samples_ = merge_samples(surface_samples(mesh, set.sample_spacing_m), set.sample_spacing_m);
  if (f->samples_.empty()) throw InputError("contact geometry: the mesh has no triangle of non-zero area");
  mark_edge_samples(mesh, std::max(set.sample_spacing_m, 5 * set.voxel_m), f->samples_);
  f->nodes_.reserve(2 * f->samples_.size() / kLeaf + 2);
  build_tree(f->samples_, 0, static_cast<int>(f->samples_.size()), f->nodes_);
  return f;
}

double SolidField::lower_bound(const Vec3& p) const {
  int c[3];
  for (int a = 0; a < 3; ++a) {
    const double x = (p[a] - coarse_origin_[a]) * coarse_inv_h_;
    // x < 0 and x ≥ n are outside the dense box, and inside it floor(x) is the truncation
    if (!(x >= 0) || x >= coarse_n_[a]) {
      // outside the dense box: the solid lies inside its bounding box
      return (bounds_.min - p).cwiseMax(p - bounds_.max).cwiseMax(0.0).norm();
    }
    c[a] = static_cast<int>(x);
  }
  return coarse_[(static_cast<std::size_t>(c[0]) * coarse_n_[1] + c[1]) * coarse_n_[2] + c[2]];
}

std::size_t SolidField::memory_bytes() const {
  return grids_->fine->memUsage() + grids_->leaves.memory_bytes() + coarse_.size() * sizeof(float) + samples_.size() * sizeof(SurfaceSample) +
         nodes_.size() * sizeof(SampleNode);
}

std::size_t SolidField::active_voxels() const { return grids_->fine->activeVoxelCount(); }

std::shared_ptr<const SolidField> cached_solid_field(const TriMesh& mesh, const FieldSettings& set) {
  // Key: a hash of the vertex and index data and the settings. Collisions of a 64-bit FNV hash
  // between the meshes of one run are not a practical concern.
  std::uint64_t key = kFnvOffset;
  auto mix = [&](const void* p, std::size_t n) { key = fnv1a_64(p, n, key); };
  mix(mesh.vertices.data(), mesh.vertices.size() * sizeof(Vec3));
  mix(mesh.triangles.data(), mesh.triangles.size() * sizeof(mesh.triangles[0]));
  mix(&set.voxel_m, sizeof set.voxel_m);
  mix(&set.sample_spacing_m, sizeof set.sample_spacing_m);
  mix(&set.interior_band_m, sizeof set.interior_band_m);
  constexpr std::size_t kRecent = 8;
  static std::mutex m;
  static std::map<std::uint64_t, std::weak_ptr<const SolidField>> cache;
  static std::deque<std::shared_ptr<const SolidField>> recent;
  auto keep = [&](const std::shared_ptr<const SolidField>& g) {
    std::erase(recent, g);
    recent.push_front(g);
    if (recent.size() > kRecent) recent.pop_back();
  };
  {
    std::lock_guard<std::mutex> lock(m);
    if (auto it = cache.find(key); it != cache.end())
      if (auto g = it->second.lock()) {
        keep(g);
        return g;
      }
  }
  auto g = SolidField::build(mesh, set);
  std::lock_guard<std::mutex> lock(m);
  if (auto it = cache.find(key); it != cache.end())
    if (auto other = it->second.lock()) return other;  // another thread was first
  std::erase_if(cache, [](const auto& kv) { return kv.second.expired(); });
  cache[key] = g;
  keep(g);
  return g;
}

double max_penetration(const SolidField& a, const Pose& X_WA, const SolidField& b, const Pose& X_WB) {
  double deepest = 0;
  std::vector<int> stack;
  auto one_way = [&](const SolidField& s, const SolidField& f, const Pose& X_FS) {
    SolidField::Probe probe(f);
    s.for_each_sample([&](const SampleNode& n) { return f.lower_bound(X_FS * n.centre_B) > n.radius_m; },
                      [&](int i) { deepest = std::max(deepest, -probe.phi(X_FS * s.samples()[i].p_B)); }, stack);
  };
  one_way(a, b, X_WB.inverse() * X_WA);
  one_way(b, a, X_WA.inverse() * X_WB);
  return deepest;
}

}  // namespace ff
