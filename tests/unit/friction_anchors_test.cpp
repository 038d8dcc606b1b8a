// FrictionAnchors: where contact samples stuck, kept per (pair, sample) across steps.
#include <gtest/gtest.h>

#include "fingerforge/sdk/friction_anchors.hpp"

using namespace ff;

namespace {
ContactPoint point(int a, int b, long long feature, const Vec3& p_W) {
  ContactPoint p;
  p.body_a = a;
  p.body_b = b;
  p.feature = feature;
  p.p_W = p_W;
  p.n_W = Vec3::UnitZ();
  return p;
}
Pose shifted(const Vec3& t) {
  Pose X = Pose::Identity();
  X.translation() = t;
  return X;
}
const auto keep = [](std::size_t, FrictionAnchor&, const FrictionAnchor&) {};
}  // namespace

// Body 0 resting on the ground (body −1) at two samples: after it moves 3 µm sideways and 1 µm
// down, each anchor's stretch is exactly that sideways move (the normal part removed), found by
// index and, once the list is reordered, by key.
TEST(FrictionAnchors, StretchIsTheTangentialMoveSinceTheSampleStuck) {
  std::vector<Pose> X_WB{shifted(Vec3(0.01, 0, 0.005))};
  std::vector<ContactPoint> pts{point(0, -1, 7, Vec3(0.01, 0, 0)), point(0, -1, 9, Vec3(0.02, 0, 0))};
  FrictionAnchors anchors;
  anchors.update(pts, X_WB, keep);
  ASSERT_EQ(anchors.size(), 2u);
  X_WB[0].translation() += Vec3(3e-6, 0, -1e-6);
  for (std::size_t i = 0; i < 2; ++i) {
    const FrictionAnchor* an = anchors.find(pts, i);
    ASSERT_NE(an, nullptr);
    const Vec3 u = FrictionAnchors::stretch(pts[i], *an, X_WB);
    EXPECT_NEAR(u.x(), 3e-6, 1e-12);
    EXPECT_NEAR(u.y(), 0, 1e-12);
    EXPECT_NEAR(u.z(), 0, 1e-12);
  }
  std::swap(pts[0], pts[1]);
  EXPECT_EQ(anchors.find(pts, 0)->key, FrictionAnchors::key(pts[0]));
  EXPECT_EQ(anchors.find(pts, 1)->key, FrictionAnchors::key(pts[1]));
  // the same sample index of another pair is another anchor
  const std::vector<ContactPoint> other{point(1, -1, 7, Vec3(0.01, 0, 0))};
  EXPECT_EQ(anchors.find(other, 0), nullptr);
}

// An old anchor survives an update only through `slide` (which may move it), a sample out of
// contact keeps its anchor for `idle_steps` updates and loses it after, and clear() forgets all.
TEST(FrictionAnchors, SlideMovesOldAnchorsAndIdleOnesExpire) {
  std::vector<Pose> X_WB{Pose::Identity()};
  const std::vector<ContactPoint> both{point(0, -1, 1, Vec3(0, 0, 0)), point(0, -1, 2, Vec3(0.01, 0, 0))};
  FrictionAnchors anchors;
  anchors.update(both, X_WB, keep, 2);
  X_WB[0] = shifted(Vec3(1e-5, 0, 0));
  // a slipping contact takes a fresh anchor where it is now: no stretch left
  anchors.update(
      both, X_WB, [](std::size_t i, FrictionAnchor& an, const FrictionAnchor& fresh) {
        if (i == 0) an = fresh;
      },
      2);
  EXPECT_NEAR(FrictionAnchors::stretch(both[0], *anchors.find(both, 0), X_WB).norm(), 0, 1e-15);
  EXPECT_NEAR(FrictionAnchors::stretch(both[1], *anchors.find(both, 1), X_WB).x(), 1e-5, 1e-15);
  // sample 2 leaves contact: kept for two updates, gone at the third
  const std::vector<ContactPoint> one{both[0]};
  for (int k = 1; k <= 3; ++k) {
    anchors.update(one, X_WB, keep, 2);
    const std::vector<ContactPoint> back{both[1]};
    EXPECT_EQ(anchors.find(back, 0) != nullptr, k <= 2) << "after " << k << " updates out of contact";
  }
  anchors.clear();
  EXPECT_EQ(anchors.find(one, 0), nullptr);
}
