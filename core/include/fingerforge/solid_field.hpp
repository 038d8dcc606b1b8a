// The contact geometry of one solid, built once per mesh (cached by content): a narrow-band
// signed distance field (OpenVDB, meshToSignedDistanceField) whose trilinear interpolant gives
// depth and, through its gradient, a normal that turns smoothly over slopes and curves; a
// coarse dense copy of a wider-band field that bounds the distance from below for culling; and
// surface samples (points on the mesh with their outward normal and area) in a sphere tree.
//
// How contacts use it: the samples of one body that lie inside another body's field are the
// contact points (depth = −φ, normal = ∇φ). The tree and the coarse bound skip every group of
// samples that cannot reach the other field, so a step costs what the touching region costs.
//
// Units SI, everything in the solid's own frame B.
#pragma once
#include <cstddef>
#include <memory>
#include <vector>

#include "fingerforge/mesh.hpp"
#include "fingerforge/sdk/scenario.hpp"  // FieldSettings

namespace ff {

struct SurfaceSample {
  Vec3 p_B;   ///< on the surface
  Vec3 n_B;   ///< outward unit normal of its triangle
  double area_m2;
  /// Within kEdgeBand of a sharp edge of its own solid (faces meeting at more than 30°): there
  /// the sample's own normal says little about the contact, which the other solid's face
  /// decides (see field_contacts.cpp).
  bool near_edge = false;
};

/// A node of the sphere tree over the samples: a leaf holds samples [begin, end).
struct SampleNode {
  Vec3 centre_B;
  double radius_m;
  int begin, end;
  int left = -1, right = -1;  ///< children, −1 for a leaf
};

class SolidField {
 public:
  /// Builds the field of a closed, outward-oriented mesh. Throws InputError for an empty one.
  static std::shared_ptr<const SolidField> build(const TriMesh& mesh, const FieldSettings& settings);
  ~SolidField();

  const std::vector<SurfaceSample>& samples() const { return samples_; }
  const std::vector<SampleNode>& nodes() const { return nodes_; }  ///< nodes_[0] is the root
  const Aabb& bounds() const { return bounds_; }
  /// The largest distance of a sample from the solid's origin (bounds how far samples move).
  const FieldSettings& settings() const { return settings_; }
  /// A cheap lower bound of the signed distance φ(p_B) (coarse field, or the bounding box).
  double lower_bound(const Vec3& p_B) const;
  /// Walks the sample tree (from node `root`, the whole tree by default): `skip(node)` true
  /// prunes a node with everything below it; each leaf that is not pruned gets `visit(sample
  /// index)` for its samples, in tree order, which is the samples' index order (a node holds
  /// samples [begin, end), its left child the first half). `stack` is the caller's scratch, so
  /// a walk allocates nothing once grown.
  template <class Skip, class Visit>
  void for_each_sample(Skip skip, Visit visit, std::vector<int>& stack, int root = 0) const {
    stack.assign(1, root);
    while (!stack.empty()) {
      const SampleNode& n = nodes_[stack.back()];
      stack.pop_back();
      if (skip(n)) continue;
      if (n.left >= 0) {
        stack.push_back(n.right);
        stack.push_back(n.left);
        continue;
      }
      for (int i = n.begin; i < n.end; ++i) visit(i);
    }
  }
  /// Bytes held: fine grid and its leaf table, coarse grid, samples and tree.
  std::size_t memory_bytes() const;
  std::size_t active_voxels() const;

  /// Reads the fine field; keeps OpenVDB's accessor cache, so one probe per thread.
  class Probe {
   public:
    explicit Probe(const SolidField& f);
    ~Probe();
    Probe(Probe&&) noexcept;
    /// Signed distance (m; < 0 inside), trilinear. Outside the narrow band: ± the band width.
    double phi(const Vec3& p_B);
    /// φ, trilinear from the 8 voxels of p's cell in one cell read (the value phi() gives);
    /// cell_gradient() then gives the interpolant's own gradient in that cell (until the next
    /// probe), for the few samples that turn out to be inside: cheap, and piecewise constant
    /// from cell to cell, so the smooth gradient() is for normals.
    double phi_cell(const Vec3& p_B);
    Vec3 cell_gradient() const;
    /// Gradient of the interpolated field by central differences one voxel apart (|∇φ| ≈ 1 in
    /// the band; ≈ 0 beyond it, where the caller must fall back on another normal).
    Vec3 gradient(const Vec3& p_B);
    /// φ as OpenVDB's sampler gives it reading the grid voxel by voxel through OpenVDB's own
    /// accessor: the reference that phi() and phi_cell(), which read the voxels through the
    /// leaf table, are checked against (tests); slower.
    double phi_through_grid(const Vec3& p_B);

   private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
  };

 private:
  SolidField() = default;
  struct Grids;
  std::unique_ptr<Grids> grids_;
  FieldSettings settings_;
  Aabb bounds_;
  std::vector<SurfaceSample> samples_;
  std::vector<SampleNode> nodes_;
  // coarse dense field: values at cell centres origin + h·(i+½, j+½, k+½)
  Vec3 coarse_origin_ = Vec3::Zero();
  double coarse_h_ = 0;
  double coarse_inv_h_ = 0;  // 1 / coarse_h_: lower_bound multiplies (a point within rounding of a cell's face may read its neighbour's bound)
  int coarse_n_[3] = {0, 0, 0};
  std::vector<float> coarse_;
};

/// Memoized field keyed by the mesh's content and the settings (thread-safe). The cache keeps a
/// field while anything uses it and the last few used (the object's and fixture's across a
/// design's evaluations); a design's many finger fields are freed with their last user.
std::shared_ptr<const SolidField> cached_solid_field(const TriMesh& mesh, const FieldSettings& settings);

/// Deepest penetration between two solids at the given poses (max over the samples of each
/// inside the other; 0 when no sample of either is inside the other).
double max_penetration(const SolidField& a, const Pose& X_WA, const SolidField& b, const Pose& X_WB);

}  // namespace ff
