// Where a contact stuck, kept from step to step (header-only, for engine plugins).
//
// Friction that only opposes sliding *velocity* lets a part creep: a compliant engine's
// regularized friction slides at v_s·F_t/(μN) under any load, and an iterative rigid solver
// that does not converge (or pushes penetration out along slanted normals) moves a wedged part
// a little every step with nothing to bring it back. An anchor remembers the two material
// points that were together when a contact sample stuck — one on each body, in its own frame —
// so that an engine can pull them back together (a spring, or a velocity target) for as long as
// friction stays inside its cone, and slide the anchor when the contact slips.
//
// Samples are identified by (body_a, body_b, ContactPoint::feature). An anchor whose sample was
// not in contact at a step is kept for a few steps (a resting part chatters on its contacts by
// a micrometre and comes back where it was).
#pragma once
#include <cstddef>
#include <unordered_map>
#include <vector>

#include "fingerforge/sdk/contact.hpp"

namespace ff {

struct FrictionAnchor {
  unsigned long long key = 0;
  Vec3 s_A = Vec3::Zero(), s_B = Vec3::Zero();  ///< the stuck material points, in a's and b's frames (W for the ground)
  int idle_steps = 0;                           ///< steps since its sample was last in contact
};

class FrictionAnchors {
 public:
  /// How many updates an anchor outlives its sample's contact: a resting part chatters on its
  /// contacts by a micrometre and comes back where it was within a few steps.
  static constexpr int kIdleSteps = 20;

  static unsigned long long key(const ContactPoint& p) {
    return static_cast<unsigned long long>(p.feature) ^ (static_cast<unsigned long long>(p.body_a + 1) << 40) ^
           (static_cast<unsigned long long>(p.body_b + 1) << 52);
  }
  /// Body `id`'s pose in `X_WB` (the identity for the ground, id −1).
  static Pose pose(const std::vector<Pose>& X_WB, int id) { return id < 0 ? Pose::Identity() : X_WB[static_cast<std::size_t>(id)]; }

  /// The anchor of points[i] if its sample has stuck since an earlier update: the entry at the
  /// same index when the point list has not changed, else by key.
  const FrictionAnchor* find(const std::vector<ContactPoint>& points, std::size_t i) const {
    const unsigned long long k = key(points[i]);
    if (i < anchors_.size() && anchors_[i].key == k) return &anchors_[i];
    const auto it = index_.find(k);
    return it == index_.end() ? nullptr : &anchors_[it->second];
  }

  /// The tangential displacement (perpendicular to p.n_W) of a's anchored material point from
  /// b's, at poses X_WB: zero while they have not moved apart since they stuck.
  static Vec3 stretch(const ContactPoint& p, const FrictionAnchor& an, const std::vector<Pose>& X_WB) {
    const Vec3 d = pose(X_WB, p.body_a) * an.s_A - pose(X_WB, p.body_b) * an.s_B;
    return d - p.n_W * p.n_W.dot(d);
  }

  /// After a step: every point in contact (points at poses X_WB) gets an anchor — a new one where
  /// it is now, or its sample's old one, which `slide(i, old, fresh)` may move (a contact that
  /// slipped: towards or onto `fresh`). Anchors of samples no longer in contact are kept for
  /// `idle_steps` updates.
  template <class Slide>
  void update(const std::vector<ContactPoint>& points, const std::vector<Pose>& X_WB, Slide slide, int idle_steps = kIdleSteps) {
    next_.clear();
    used_.assign(anchors_.size(), 0);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const ContactPoint& p = points[i];
      const FrictionAnchor fresh{key(p), pose(X_WB, p.body_a).inverse() * p.p_W, pose(X_WB, p.body_b).inverse() * p.p_W, 0};
      FrictionAnchor an = fresh;
      if (const FrictionAnchor* old = find(points, i)) {
        used_[static_cast<std::size_t>(old - anchors_.data())] = 1;
        an = *old;
        an.idle_steps = 0;
        slide(i, an, fresh);
      }
      next_.push_back(an);
    }
    for (std::size_t j = 0; j < anchors_.size(); ++j)
      if (!used_[j] && anchors_[j].idle_steps < idle_steps) {
        next_.push_back(anchors_[j]);
        ++next_.back().idle_steps;
      }
    anchors_.swap(next_);
    index_.clear();
    for (std::size_t i = 0; i < anchors_.size(); ++i) index_.emplace(anchors_[i].key, i);
  }

  /// Bodies were placed anew (not moved by the dynamics): nothing stuck survives that.
  void clear() {
    anchors_.clear();
    index_.clear();
  }
  std::size_t size() const { return anchors_.size(); }

 private:
  std::vector<FrictionAnchor> anchors_, next_;  // anchors_ aligned with the last update's points
  std::unordered_map<unsigned long long, std::size_t> index_;
  std::vector<char> used_;
};

}  // namespace ff
