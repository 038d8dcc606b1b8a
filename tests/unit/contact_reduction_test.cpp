// pick_spread_points: which points of a contact patch the engines keep.
#include <gtest/gtest.h>

#include <algorithm>

#include "fingerforge/sdk/contact_reduction.hpp"
#include "fingerforge/pose.hpp"

using namespace ff;

namespace {
struct Patch {
  std::vector<Vec3> p;
  std::vector<double> depth;
  std::vector<std::size_t> pick(std::size_t k) const {
    std::vector<double> scratch;
    std::vector<std::size_t> out;
    pick_spread_points(
        p.size(), k, [&](std::size_t i) { return depth[i]; },
        [&](std::size_t i, std::size_t j) { return (p[i] - p[j]).squaredNorm(); }, scratch, out);
    return out;
  }
};
// 5 × 5 points on a 4 mm square, deepest in the middle
Patch square() {
  Patch s;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) {
      s.p.emplace_back(0.001 * i, 0.001 * j, 0);
      s.depth.push_back(1e-4 - 1e-6 * (std::abs(i - 2) + std::abs(j - 2)));
    }
  return s;
}
}  // namespace

TEST(ContactReduction, DeepestThenTheCornersThenTheEdgeMiddles) {
  const Patch s = square();
  const auto k = s.pick(9);
  ASSERT_EQ(k.size(), 9u);
  EXPECT_EQ(k[0], 12u);  // the centre, deepest
  // the four corners next, each the farthest from what is kept; ties go to the lower index:
  // 0 first, then 4 (as far from the centre and from 0 as 24 is)
  EXPECT_EQ(k[1], 0u);
  EXPECT_EQ(k[2], 4u);
  std::vector<std::size_t> corners(k.begin() + 1, k.begin() + 5);
  std::sort(corners.begin(), corners.end());
  EXPECT_EQ(corners, (std::vector<std::size_t>{0, 4, 20, 24}));
  // then the middles of the edges (2, 10, 14, 22)
  std::vector<std::size_t> middles(k.begin() + 5, k.end());
  std::sort(middles.begin(), middles.end());
  EXPECT_EQ(middles, (std::vector<std::size_t>{2, 10, 14, 22}));
}

TEST(ContactReduction, StopsAtKAndAtDuplicates) {
  const Patch s = square();
  EXPECT_EQ(s.pick(3).size(), 3u);
  EXPECT_TRUE(s.pick(0).empty());
  Patch same;  // four reports of one point: one is kept
  same.p.assign(4, Vec3(0.01, 0, 0));
  same.depth = {1e-5, 2e-5, 2e-5, 0};
  EXPECT_EQ(same.pick(6), (std::vector<std::size_t>{1}));
  EXPECT_TRUE(Patch{}.pick(6).empty());
}
