// Contacts from distance fields, for every engine (field_contacts.hpp). Per pair of bodies a
// and b: the samples of a inside b's field and of b inside a's field. Both surfaces are
// sampled because either can carry the feature that matters: a's edge pressed into b's face is
// found among a's samples, b's edge into a's face among b's.
#include "fingerforge/field_contacts.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <optional>

#include "fingerforge/sdk/contact_reduction.hpp"

namespace ff {
namespace {

bool is_finger(BodyRole r) { return r == BodyRole::FingerLeft || r == BodyRole::FingerRight; }

struct Candidate {
  Vec3 sample_W;  // the sample, on its own surface
  Vec3 p_F;       // the sample in the frame of the field it is inside
  double depth;
  double area;
  int side;  // 0: a sample of a in b's field, 1: of b in a's, 2: of a below the ground plane
  int sample;
  bool field_normal;  // the normal is the field's gradient, else the sample's own face's
  Vec3 dir_W;         // the normal chosen from the cell's gradient, from F towards S
};

// Which normal a sample of solid S inside the field of solid F takes: F's gradient (turned
// smoothly over slopes and curves) or the sample's own face normal, both as pointing from F
// towards S.
// - They agree within 3°: the gradient.
// - They do not: follow the gradient out of F by the depth, to q on F's surface. In a true
//   contact q lies off S's surface by about that depth (a curved part on a flat face, a corner
//   pressed into a face): the gradient. Where q lies on S's surface instead, the gradient runs
//   along S: F has an edge there, and its side face is the nearest surface (a slab under the
//   leading edge of a sliding part, a finger face under the rim of a thin wall). Taken as a
//   contact that point would push sideways and stop the part; the sample's own face is the
//   contact there — unless the sample itself sits at an edge of S (its face then says little,
//   and F's face decides).
// - A sample less than a tenth of a voxel deep keeps its own face's normal (unless it sits at
//   an edge of S): it cannot tell the cases apart, the surfaces are tangent there anyway, and
//   the gradient's blend near an edge of F would tilt it into a small ramp.
// - Beyond the fine band (|∇φ| ≈ 0: a deep penetration) the sample's own normal is all there is.
constexpr double kAgree = 0.99863;     // cos 3°
constexpr double kSmoothNear = 0.99863;  // cos 3°

// Two edges crossing — a peg's rim across a finger's groove edge — have a contact normal
// perpendicular to both; F's gradient there is the normal of whichever of F's faces is nearer,
// and with it the contact would push along that face (a finger's flat face beside a groove
// holding a peg that must slide down the groove's flank). So an edge sample of S is left out
// where F has a convex edge next to the point q it reaches on F's surface: F's own edge
// samples inside S carry that contact, with S's gradient (the sampling of both surfaces,
// above). F has one there if a voxel away from q on some side, across u, its gradient has
// turned by more than 10° and its surface falls away (φ there above a tenth of the voxel). A
// concave corner of F (a pocket's floor meeting its chamfer) rises instead: an edge of S pressed
// into it keeps F's gradient, which is what centres a box in its pocket.
constexpr double kSmoothAround = 0.98481;  // cos 10°
bool convex_edge_near(SolidField::Probe& probe, const Vec3& q_F, const Vec3& u_F, double voxel_m) {
  const Vec3 t1 = u_F.unitOrthogonal(), t2 = u_F.cross(t1);
  for (const Vec3& t : {t1, Vec3(-t1), t2, Vec3(-t2)}) {
    const Vec3 p = q_F + voxel_m * t;
    const Vec3 g = probe.gradient(p);
    const double len = g.norm();
    if ((len < 0.5 || g.dot(u_F) < kSmoothAround * len) && probe.phi(p) > 0.1 * voxel_m) return true;
  }
  return false;
}

// How far any point of a solid within the sphere (centre c, radius r, in its own frame) moves
// between poses X0 and X: X p − X0 p = (R − R0)(p − c) + (X c − X0 c), so at most
// |X c − X0 c| + ‖R − R0‖·r, and ‖R − R0‖₂ = 2 sin(θ/2) = √(3 − tr R0ᵀR) for the rotation θ
// between them. About the samples' own centre, not the body's origin: a body whose origin lies
// off its surface (a part's mesh origin at a corner, a fixture's in the plate) would otherwise
// count its rotations at a lever arm up to twice its size.
struct Sphere {
  Vec3 c = Vec3::Zero();
  double r = 0;
};
// The motion from X0 to X, ready to bound many spheres: X c − X0 c = D c + dt.
struct Motion {
  Motion(const Pose& X0, const Pose& X)
      : D(X.linear() - X0.linear()), dt(X.translation() - X0.translation()),
        rot(std::sqrt(std::max(0.0, 3.0 - (X0.linear().transpose() * X.linear()).trace()))) {}
  double of(const Vec3& c, double r) const { return (D * c + dt).norm() + rot * r; }
  Mat3 D;
  Vec3 dt;
  double rot;  // ‖R − R0‖₂
};

// One contact point as found, in the frames of its two bodies, for find_tracked.
struct Tracked {
  Vec3 s_A, s_B;     // the point, fixed to a and to b
  Vec3 n_F;          // the normal, fixed to the body whose field it came from (F)
  bool normal_on_b;  // F = b (a's sample in b's field, or the ground), else F = a
  double depth_m, area_m2;
  long long feature;
};
// The points of one unit (a body against the ground plane, or a pair) when it was last found.
struct UnitCache {
  bool valid = false;
  bool manifold = false;
  Pose X_ab = Pose::Identity();  // b's pose in a's frame then (the ground: a's in W)
  std::vector<Tracked> points;
};
// The samples of one body within kMarginVoxels of the other's field when they were listed,
// and how far outside all the others were, region by region: while a region has moved less
// than its clearance / kLipschitz relative to the field, none of its unlisted samples can
// have reached it. A region is a tree node that a walk culled, or a leaf it visited (its
// unlisted samples), each with the relative pose of the walk that found it: a full walk's,
// or that of a later walk of only the regions that had moved too far (a large body turning a
// little moves its far side a lot, and a part pushed across its pocket moves near the pocket
// first). So a walk visits what may have come near, not the whole body again.
struct NearList {
  bool valid = false;
  std::vector<Pose> X_FS;      // per walk since the last full one: the relative pose then
  std::vector<double> clear_m;  // per walk: the nearest clearance among its regions (∞: none)
  struct Region {
    int node;
    double clear_m;
    int walk;
  };
  std::vector<Region> regions;
  struct Listed {
    int sample;
    double phi;  // its φ when last probed
    Vec3 p_F;    // and where it was then in the field's frame
  };
  std::vector<Listed> near;   // in sample order (a full walk's order)
  std::vector<char> listed;   // per sample: in near
};
// What a query's first find left of one pair (field_contacts.hpp's cache): every grasp of a
// scenario begins with the part in its fixture at the same pose, so the pair's first find — a
// full walk of both near lists, the most expensive find of a grasp (about 1 ms on the bracket
// in its pocket) — is the same for all of them. Keyed by the two bodies' exact world poses (the
// points are in W); its content is what a find at those poses computes, so a query that takes it
// gets the same numbers.
struct FirstFind {
  bool valid = false;
  bool manifold = false;
  Pose X_WA = Pose::Identity(), X_WB = Pose::Identity();  // the key: the pair's world poses
  std::vector<ContactPoint> points;
  std::vector<int> sides;  // emitted_side_ of each point
  NearList near[2];        // a's samples in b's field, b's in a's
};

class FieldContactModel;

class FieldContactQuery final : public ContactQuery {
 public:
  explicit FieldContactQuery(const FieldContactModel& m);
  void find(const std::vector<Pose>& X_WB, bool manifold, std::vector<ContactPoint>& out) override {
    find_tracked(X_WB, manifold, 0.0, out);
  }
  void find_tracked(const std::vector<Pose>& X_WB, bool manifold, double tolerance_m, std::vector<ContactPoint>& out) override;

 private:
  // Whether unit u's bodies a, b (b < 0: the ground) are within tolerance of their relative
  // pose at its last find; if so its tracked points are appended to out.
  bool reuse(UnitCache& u, int a, int b, const std::vector<Pose>& X_WB, bool manifold, double tolerance_m,
             std::vector<ContactPoint>& out);
  void remember(UnitCache& u, int a, int b, const std::vector<Pose>& X_WB, bool manifold, const std::vector<ContactPoint>& out,
                std::size_t first);
  static constexpr std::size_t kMaxWalks = 8;  // partial walks before the next full one
  void collect(int s_body, int f_body, int side, const std::vector<Pose>& X_WB, NearList& list);
  void collect_ground(int body, const Pose& X_WB);
  void emit(int a, int b, const std::vector<Pose>& X_WB, bool manifold, std::vector<ContactPoint>& out);

  const FieldContactModel& model_;
  std::vector<std::optional<SolidField::Probe>> probes_;
  std::vector<Candidate> cand_;
  std::vector<int> stack_;
  std::vector<double> dist_;
  std::vector<std::size_t> picked_;
  std::vector<NearList> near_;  // two per pair: a's samples in b's field, b's in a's
  // A collect's scratch: per walk of the list, its motion since and whether its nearest region
  // may have moved too far; the nodes of the regions walked again; the walks' new indices once
  // those without regions are dropped.
  struct WalkMotion {
    WalkMotion(const Pose& X0, const Pose& X) : motion(X0, X) {}
    Motion motion;
    bool moved = false;
  };
  std::vector<WalkMotion> moved_;
  std::vector<int> walk_from_;
  std::vector<int> walk_index_;
  std::vector<int> emitted_side_;  // per point of out: its candidate's side (see Candidate)
  std::vector<UnitCache> units_;   // one per body (its ground unit), then one per pair
};

class FieldContactModel final : public ContactModel {
 public:
  FieldContactModel(std::vector<ContactBody> b, bool ground, double ground_z, int k)
      : bodies(std::move(b)), ground_plane(ground), ground_z_m(ground_z), points_per_pair(std::max(1, k)) {
    for (int i = 0; i < static_cast<int>(bodies.size()); ++i)
      for (int j = i + 1; j < static_cast<int>(bodies.size()); ++j) {
        const ContactBody &a = bodies[i], &c = bodies[j];
        if (!a.field || !c.field || (!a.moving && !c.moving)) continue;
        if ((is_finger(a.role) && c.role == BodyRole::GripperBase) || (is_finger(c.role) && a.role == BodyRole::GripperBase))
          continue;
        pairs.emplace_back(i, j);
      }
    first_.resize(pairs.size());
  }
  std::unique_ptr<ContactQuery> make_query() const override { return std::make_unique<FieldContactQuery>(*this); }

  // Pair p's first find at world poses X_WA, X_WB, if a query has found it at exactly those
  // (FirstFind): its points and sides appended to out and sides, its near lists copied.
  bool take_first(std::size_t p, const Pose& X_WA, const Pose& X_WB, bool manifold, NearList& near_a, NearList& near_b,
                  std::vector<ContactPoint>& out, std::vector<int>& sides) const {
    std::lock_guard<std::mutex> lock(first_mutex_);
    const FirstFind& f = first_[p];
    if (!f.valid || f.manifold != manifold || !same_pose(f.X_WA, X_WA) || !same_pose(f.X_WB, X_WB)) return false;
    out.insert(out.end(), f.points.begin(), f.points.end());
    sides.insert(sides.end(), f.sides.begin(), f.sides.end());
    near_a = f.near[0];
    near_b = f.near[1];
    ++taken_;
    return true;
  }
  std::size_t first_finds_taken() const {
    std::lock_guard<std::mutex> lock(first_mutex_);
    return taken_;
  }
  // A query's first find of pair p (points and sides from index `first` on), kept if none is yet.
  void offer_first(std::size_t p, const Pose& X_WA, const Pose& X_WB, bool manifold, const NearList& near_a, const NearList& near_b,
                   const std::vector<ContactPoint>& out, const std::vector<int>& sides, std::size_t first) const {
    std::lock_guard<std::mutex> lock(first_mutex_);
    FirstFind& f = first_[p];
    if (f.valid) return;
    f.valid = true;
    f.manifold = manifold;
    f.X_WA = X_WA;
    f.X_WB = X_WB;
    f.points.assign(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
    f.sides.assign(sides.begin() + static_cast<std::ptrdiff_t>(first), sides.end());
    f.near[0] = near_a;
    f.near[1] = near_b;
  }

  std::vector<ContactBody> bodies;
  std::vector<std::pair<int, int>> pairs;
  bool ground_plane;
  double ground_z_m;
  int points_per_pair;

 private:
  static bool same_pose(const Pose& x, const Pose& y) { return x.matrix() == y.matrix(); }
  mutable std::mutex first_mutex_;
  mutable std::vector<FirstFind> first_;  // per pair
  mutable std::size_t taken_ = 0;         // finds taken from it (first_finds_taken)
};

FieldContactQuery::FieldContactQuery(const FieldContactModel& m) : model_(m) {
  probes_.resize(m.bodies.size());
  for (std::size_t i = 0; i < m.bodies.size(); ++i)
    if (m.bodies[i].field) probes_[i].emplace(*m.bodies[i].field);
  near_.resize(2 * m.pairs.size());
  units_.resize(m.bodies.size() + m.pairs.size());
}

void FieldContactQuery::find_tracked(const std::vector<Pose>& X_WB, bool manifold, double tolerance_m, std::vector<ContactPoint>& out) {
  out.clear();
  emitted_side_.clear();
  const bool track = tolerance_m > 0;
  if (model_.ground_plane)
    for (int j = 0; j < static_cast<int>(model_.bodies.size()); ++j) {
      if (!model_.bodies[j].field || !model_.bodies[j].moving) continue;
      UnitCache& u = units_[j];
      if (track && reuse(u, j, -1, X_WB, manifold, tolerance_m, out)) continue;
      const std::size_t first = out.size();
      cand_.clear();
      collect_ground(j, X_WB[j]);
      emit(j, -1, X_WB, manifold, out);
      if (track) remember(u, j, -1, X_WB, manifold, out, first);
    }
  for (std::size_t p = 0; p < model_.pairs.size(); ++p) {
    const auto [a, b] = model_.pairs[p];
    UnitCache& u = units_[model_.bodies.size() + p];
    if (track && reuse(u, a, b, X_WB, manifold, tolerance_m, out)) continue;
    const std::size_t first = out.size();
    NearList &near_a = near_[2 * p], &near_b = near_[2 * p + 1];
    const bool first_find = !near_a.valid && !near_b.valid;
    if (!first_find || !model_.take_first(p, X_WB[a], X_WB[b], manifold, near_a, near_b, out, emitted_side_)) {
      cand_.clear();
      collect(a, b, 0, X_WB, near_a);
      collect(b, a, 1, X_WB, near_b);
      emit(a, b, X_WB, manifold, out);
      if (first_find) model_.offer_first(p, X_WB[a], X_WB[b], manifold, near_a, near_b, out, emitted_side_, first);
    }
    if (track) remember(u, a, b, X_WB, manifold, out, first);
  }
}

double motion_bound(const Pose& X0, const Pose& X, const Sphere& s) { return Motion(X0, X).of(s.c, s.r); }
// The sphere of a field's samples: its sample tree's root (a field always has samples).
Sphere samples_sphere(const SolidField& f) { return {f.nodes()[0].centre_B, f.nodes()[0].radius_m}; }

bool FieldContactQuery::reuse(UnitCache& u, int a, int b, const std::vector<Pose>& X_WB, bool manifold, double tolerance_m,
                              std::vector<ContactPoint>& out) {
  if (!u.valid || u.manifold != manifold) return false;
  const Pose X_WA = X_WB[a];
  const Pose X_WBb = b < 0 ? Pose::Identity() : X_WB[b];
  const Sphere s_a = samples_sphere(*model_.bodies[a].field);
  if (b < 0) {
    if (motion_bound(u.X_ab, X_WA, s_a) >= tolerance_m) return false;
  } else {
    // every point of either surface: b's samples seen from a, and a's from b
    const Pose X_ab = X_WA.inverse() * X_WBb;
    const Sphere s_b = samples_sphere(*model_.bodies[b].field);
    if (motion_bound(u.X_ab, X_ab, s_b) >= tolerance_m || motion_bound(u.X_ab.inverse(), X_ab.inverse(), s_a) >= tolerance_m)
      return false;
  }
  for (const Tracked& t : u.points) {
    const Vec3 p_A = X_WA * t.s_A, p_B = X_WBb * t.s_B;
    const Vec3 n_W = (t.normal_on_b ? X_WBb.linear() : X_WA.linear()) * t.n_F;
    // a moving into b along −n deepens the contact by as much
    const double depth = t.depth_m - n_W.dot(p_A - p_B);
    if (depth <= 0) continue;
    ContactPoint cp;
    cp.body_a = a;
    cp.body_b = b;
    cp.p_W = 0.5 * (p_A + p_B);
    cp.n_W = n_W;
    cp.depth_m = depth;
    cp.area_m2 = t.area_m2;
    cp.feature = t.feature;
    out.push_back(cp);
    emitted_side_.push_back(t.normal_on_b ? 0 : 1);
  }
  return true;
}

void FieldContactQuery::remember(UnitCache& u, int a, int b, const std::vector<Pose>& X_WB, bool manifold,
                                 const std::vector<ContactPoint>& out, std::size_t first) {
  const Pose X_WA = X_WB[a];
  const Pose X_WBb = b < 0 ? Pose::Identity() : X_WB[b];
  u.valid = true;
  u.manifold = manifold;
  u.X_ab = b < 0 ? X_WA : Pose(X_WA.inverse() * X_WBb);
  u.points.clear();
  for (std::size_t i = first; i < out.size(); ++i) {
    const ContactPoint& cp = out[i];
    const bool on_b = emitted_side_[i] != 1;  // side 1: b's sample in a's field
    const Mat3& R_WF = on_b ? X_WBb.linear() : X_WA.linear();
    u.points.push_back({X_WA.inverse() * cp.p_W, X_WBb.inverse() * cp.p_W, R_WF.transpose() * cp.n_W, on_b, cp.depth_m, cp.area_m2,
                        cp.feature});
  }
}

// The samples of body s inside the field of body f. Which samples can be inside is known from
// the walks of the tree while the bodies have moved little relative to each other (NearList):
// the fine field's trilinear interpolant changes by at most kLipschitz per metre (each partial
// derivative is a blend of neighbouring voxel differences, each at most one voxel for a
// distance field), so a sample that was c or more outside cannot be inside before its region
// has moved c / kLipschitz. A walk skips the tree's nodes whose sphere cannot come within the
// margin of f (by its coarse lower bound) and lists the samples within it; a region that has
// moved too far is walked again, alone. Either way every sample that is inside is found and
// the result is that of a full walk: the list only saves the walk and the probes of samples
// far from the surface. A listed sample keeps its φ of its last probe: while that exceeds how
// far φ can have fallen since (kLipschitz times how far it moved), it cannot be inside, and is
// not probed either — a part resting in its pocket probes only the samples that touch.
constexpr double kLipschitz = 2.0;  // ≥ √3, the interpolant's bound
// The margin, in fine voxels: the list holds every sample within it. A wider list is walked
// again less often but checks more samples at every step; since a walk visits only the regions
// that may have moved too far, the narrow one costs least (callgrind, find_tracked over
// simulate bracket ifm --perturb 20: 1.54 G instructions at 1 voxel, 1.59 G at 1.5, 1.60 G at 2;
// full walks at 1 voxel: 1.66 G). At most 2: the margin plus a voxel (`reach` in collect)
// stays within the fine band's 3 outside, so "within the margin" is a real distance and not
// the band's background value.
constexpr double kMarginVoxels = 1.0;
// A listed sample whose φ then was more than its possible fall since is outside now and not
// probed; this slack (far above the interpolant's rounding, far below any contact depth) keeps
// the test on the safe side.
constexpr double kSkipSlack_m = 1e-9;

void FieldContactQuery::collect(int s_body, int f_body, int side, const std::vector<Pose>& X_WB, NearList& list) {
  const SolidField& s = *model_.bodies[s_body].field;
  const SolidField& f = *model_.bodies[f_body].field;
  SolidField::Probe& probe = *probes_[f_body];
  SolidField::Probe& own_probe = *probes_[s_body];
  const Pose X_FS = X_WB[f_body].inverse() * X_WB[s_body];
  const double voxel = f.settings().voxel_m;
  const double min_depth = 0.1 * voxel;
  const double margin = kMarginVoxels * voxel;
  // both fields sampled: each side's samples stand for half of the touching area
  const double share = 0.5;
  constexpr double kNone = std::numeric_limits<double>::infinity();
  // right after the sample's probe: its gradient comes from the cell that probe read
  auto take_if_inside = [&](int i, double phi, const Vec3& p_F) {
    if (phi >= 0) return;
    const Vec3 g_F = probe.cell_gradient();
    const SurfaceSample& smp = s.samples()[i];
    const Vec3 own_F = -(X_FS.linear() * smp.n_B);
    const double len = g_F.norm();
    bool field = false;
    if (len >= 0.5 && (-phi >= min_depth || smp.near_edge)) {
      const Vec3 u_F = g_F / len;
      field = own_F.dot(u_F) >= kAgree;
      if (!field) {
        const Vec3 q_F = p_F - phi * u_F;  // −φ = depth, along the gradient
        field = own_probe.phi(X_FS.inverse() * q_F) >= -0.5 * phi;
        if (!field && smp.near_edge) {
          // an edge of S pressed into F: F's face decides — unless F has an edge there too
          if (convex_edge_near(probe, q_F, u_F, voxel)) return;
          field = true;
        }
      }
    }
    const Vec3 dir_W = X_WB[f_body].linear() * (field ? Vec3(g_F / len) : own_F);
    cand_.push_back({X_WB[s_body] * smp.p_B, p_F, -phi, share * smp.area_m2, side, i, field, dir_W});
  };
  const SampleNode* nodes = s.nodes().data();
  // Which regions may have come within reach since their walk: per walk at once where the
  // whole body has moved less than its nearest region allows, else region by region.
  bool full = !list.valid;
  walk_from_.clear();
  if (!full) {
    // each walk's motion since, and whether its nearest region may have moved too far
    moved_.clear();
    bool any = false;
    for (std::size_t w = 0; w < list.X_FS.size(); ++w) {
      moved_.emplace_back(list.X_FS[w], X_FS);
      any |= moved_[w].moved = kLipschitz * moved_[w].motion.of(nodes[0].centre_B, nodes[0].radius_m) >= list.clear_m[w];
    }
    if (any) {
      // the regions that have moved too far leave the list, to be walked again below
      std::size_t kept = 0;
      for (const NearList::Region& r : list.regions) {
        const WalkMotion& m = moved_[static_cast<std::size_t>(r.walk)];
        if (m.moved && kLipschitz * m.motion.of(nodes[r.node].centre_B, nodes[r.node].radius_m) >= r.clear_m)
          walk_from_.push_back(r.node);
        else
          list.regions[kept++] = r;
      }
      list.regions.resize(kept);
      // too many walks kept apart: start again from a full one (the list would only grow)
      if (!walk_from_.empty() && list.X_FS.size() >= kMaxWalks) full = true;
    }
  }
  if (full) {
    list.valid = true;
    list.X_FS.clear();
    list.clear_m.clear();
    list.regions.clear();
    // unmark what was listed (clearing every sample's mark was 1.7 % of the contact search)
    if (list.listed.size() != s.samples().size()) list.listed.assign(s.samples().size(), 0);
    for (const NearList::Listed& l : list.near) list.listed[static_cast<std::size_t>(l.sample)] = 0;
    list.near.clear();
    walk_from_.assign(1, 0);
  }
  if (!walk_from_.empty()) {
    // Walk the tree below each node of walk_from_ (the root for a full walk) at this pose: list
    // the samples within the margin that are not listed yet, and record the clearance of the
    // rest. A full walk takes the samples inside as it goes; a partial one leaves that to the
    // pass over the list below, which sees its new samples at the pose they were listed at.
    const int walk = static_cast<int>(list.X_FS.size());
    list.X_FS.push_back(X_FS);
    list.clear_m.push_back(kNone);
    const std::size_t first_new = list.near.size();
    // the coarse bound is ≤ φ, and the interpolant ≥ φ − √3/2 voxel: above margin + voxel the
    // interpolant is above the margin
    const double reach = margin + voxel;
    // How far outside each region's unlisted samples are: a culled node's at least its bound
    // less a voxel (the interpolant's undershoot), a probed sample its φ. The leaf being
    // visited (its samples come right after cannot_reach passed it) gathers the clearance of
    // its unlisted samples so far.
    int leaf = -1;
    double leaf_clear = kNone;
    auto close_leaf = [&] {
      if (leaf >= 0 && leaf_clear < kNone) list.regions.push_back({leaf, leaf_clear, walk});
      leaf = -1;
      leaf_clear = kNone;
    };
    auto unlisted = [&](double clear_m) { leaf_clear = std::min(leaf_clear, clear_m); };
    auto cannot_reach = [&](const SampleNode& n) {
      close_leaf();
      const double lb = f.lower_bound(X_FS * n.centre_B) - n.radius_m;
      if (lb <= reach) {
        if (n.left < 0) leaf = static_cast<int>(&n - nodes);
        return false;
      }
      list.regions.push_back({static_cast<int>(&n - nodes), lb - voxel, walk});
      return true;
    };
    auto probe_sample = [&](int i) {
      if (list.listed[static_cast<std::size_t>(i)]) return;  // probed from the list below
      const Vec3 p_F = X_FS * s.samples()[i].p_B;
      // the coarse bound first: one array read against the fine field's eight
      if (const double lb = f.lower_bound(p_F); lb > reach) {
        unlisted(lb - voxel);
        return;
      }
      const double phi = probe.phi_cell(p_F);
      if (phi >= margin) {
        unlisted(phi);
        return;
      }
      list.near.push_back({i, phi, p_F});
      list.listed[static_cast<std::size_t>(i)] = 1;
      if (full) take_if_inside(i, phi, p_F);
    };
    for (const int node : walk_from_) {
      s.for_each_sample(cannot_reach, probe_sample, stack_, node);
      close_leaf();
    }
    if (!full) {
      // the new samples into sample order, as a full walk lists them
      auto by_sample = [](const NearList::Listed& x, const NearList::Listed& y) { return x.sample < y.sample; };
      const auto new_begin = list.near.begin() + static_cast<std::ptrdiff_t>(first_new);
      std::sort(new_begin, list.near.end(), by_sample);
      std::inplace_merge(list.near.begin(), new_begin, list.near.end(), by_sample);
    }
    // each walk's nearest clearance, over the regions it still has; a walk left without any
    // is dropped
    std::fill(list.clear_m.begin(), list.clear_m.end(), kNone);
    for (const NearList::Region& r : list.regions)
      list.clear_m[static_cast<std::size_t>(r.walk)] = std::min(list.clear_m[static_cast<std::size_t>(r.walk)], r.clear_m);
    walk_index_.assign(list.X_FS.size(), -1);
    std::size_t walks = 0;
    for (std::size_t w = 0; w < list.X_FS.size(); ++w) {
      if (list.clear_m[w] == kNone) continue;
      walk_index_[w] = static_cast<int>(walks);
      list.X_FS[walks] = list.X_FS[w];
      list.clear_m[walks++] = list.clear_m[w];
    }
    list.X_FS.resize(walks);
    list.clear_m.resize(walks);
    for (NearList::Region& r : list.regions) r.walk = walk_index_[static_cast<std::size_t>(r.walk)];
    if (full) return;
  }
  // The listed samples, in sample order: each is probed unless it cannot be inside — its φ when
  // last probed was more than how far φ can have fallen since (kLipschitz times how far it
  // moved). A probe renews that φ and place, so a sample sliding past the field at a distance
  // is probed again only once it has moved half that distance since.
  for (NearList::Listed& l : list.near) {
    const Vec3 p_F = X_FS * s.samples()[l.sample].p_B;
    // still at φ ≥ 0 wherever it went, so not inside: not probed (kSkipSlack_m against rounding)
    if (l.phi - kLipschitz * (p_F - l.p_F).norm() > kSkipSlack_m) continue;
    const double phi = probe.phi_cell(p_F);
    l.phi = phi;
    l.p_F = p_F;
    take_if_inside(l.sample, phi, p_F);
  }
}

void FieldContactQuery::collect_ground(int body, const Pose& X_WB) {
  const SolidField& s = *model_.bodies[body].field;
  const double z0 = model_.ground_z_m;
  auto above_plane = [&](const SampleNode& n) { return (X_WB * n.centre_B).z() - n.radius_m > z0; };
  auto take_if_below = [&](int i) {
    const SurfaceSample& smp = s.samples()[i];
    const Vec3 p_W = X_WB * smp.p_B;
    if (p_W.z() < z0) cand_.push_back({p_W, p_W, z0 - p_W.z(), smp.area_m2, 2, i, false, Vec3::UnitZ()});
  };
  s.for_each_sample(above_plane, take_if_below, stack_);
}

// Turns one pair's candidates into contact points; normals only for the points kept.
void FieldContactQuery::emit(int a, int b, const std::vector<Pose>& X_WB, bool manifold, std::vector<ContactPoint>& out) {
  const std::size_t n = cand_.size();
  if (n == 0) return;
  const std::size_t k = static_cast<std::size_t>(model_.points_per_pair);
  if (manifold && n > k) {
    pick_spread_points(
        n, k, [&](std::size_t i) { return cand_[i].depth; },
        [&](std::size_t i, std::size_t j) { return (cand_[i].sample_W - cand_[j].sample_W).squaredNorm(); }, dist_, picked_);
  } else {
    picked_.resize(n);
    for (std::size_t i = 0; i < n; ++i) picked_[i] = i;
  }
  // a manifold's points share the pair's touching area; otherwise each sample keeps its own
  double area_each = 0;
  if (manifold) {
    for (const Candidate& c : cand_) area_each += c.area;
    area_each /= static_cast<double>(picked_.size());
  }
  for (std::size_t idx : picked_) {
    const Candidate& c = cand_[idx];
    ContactPoint cp;
    cp.body_a = a;
    cp.body_b = b;
    cp.depth_m = c.depth;
    cp.area_m2 = manifold ? area_each : c.area;
    if (c.side == 2) {
      cp.n_W = Vec3::UnitZ();
    } else {
      // the penetrated field's gradient points out of it, towards the sample's own body
      const int f_body = c.side == 0 ? b : a;
      Vec3 dir = c.dir_W;
      if (c.field_normal) {
        // the smooth gradient where it stays near the cell's (it reaches a voxel further, and
        // close to an edge of F it can turn where the cell's did not)
        const Vec3 g = X_WB[f_body].linear() * probes_[f_body]->gradient(c.p_F);
        const double len = g.norm();
        if (len > 0.5 && g.dot(dir) >= kSmoothNear * len) dir = g / len;
      }
      cp.n_W = c.side == 0 ? dir : Vec3(-dir);
    }
    // the sample lies on its own surface; the other surface is `depth` away along the normal
    const double towards_other = c.side == 1 ? -1.0 : 1.0;
    cp.p_W = c.sample_W + towards_other * 0.5 * c.depth * cp.n_W;
    cp.feature = (static_cast<long long>(c.side) << 32) | c.sample;
    out.push_back(cp);
    emitted_side_.push_back(c.side);
  }
}

}  // namespace

std::size_t first_finds_taken(const ContactModel& model) {
  const auto* m = dynamic_cast<const FieldContactModel*>(&model);
  return m ? m->first_finds_taken() : 0;
}

std::shared_ptr<const ContactModel> make_field_contact_model(std::vector<ContactBody> bodies, bool ground_plane,
                                                             double ground_z_m, int points_per_pair) {
  return std::make_shared<FieldContactModel>(std::move(bodies), ground_plane, ground_z_m, points_per_pair);
}

std::shared_ptr<const ContactModel> contact_model_for(const ModelDesc& desc, const std::vector<std::shared_ptr<const SolidField>>& fields,
                                                      bool ground_plane, double ground_z_m, int points_per_pair) {
  std::vector<ContactBody> bodies;
  for (std::size_t i = 0; i < desc.bodies.size(); ++i)
    bodies.push_back({i < fields.size() ? fields[i] : nullptr, desc.bodies[i].role,
                      desc.bodies[i].dynamic || desc.bodies[i].role == BodyRole::GripperBase});
  return make_field_contact_model(std::move(bodies), ground_plane, ground_z_m, points_per_pair);
}

}  // namespace ff
