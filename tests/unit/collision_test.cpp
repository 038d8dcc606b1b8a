// Layered depth images and the box decomposition, against shapes with known answers.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <numbers>
#include <random>

#include "fingerforge/collision.hpp"
#include "fingerforge/depth_image.hpp"

using namespace ff;

TEST(DepthImage, CubeColumnsHaveOneIntervalOfItsHeight) {
  const TriMesh m = make_box_mesh(Vec3(0.01, 0.01, 0.01));
  ColumnGrid g{-0.0095, -0.0095, 0.001, 0.001, 20, 20};
  const DepthImage img = layered_depth_image(m, g);
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i) {
      ASSERT_EQ(img.at(i, j).size(), 1u);
      EXPECT_NEAR(img.at(i, j)[0].first, -0.01, 1e-12);
      EXPECT_NEAR(img.at(i, j)[0].second, 0.01, 1e-12);
    }
}

TEST(DepthImage, TwoStackedBoxesGiveTwoIntervals) {
  TriMesh m = make_box_mesh(Vec3(0.01, 0.01, 0.005), make_pose(Vec3(0, 0, 0), Vec3::Zero()));
  append(m, make_box_mesh(Vec3(0.01, 0.01, 0.005), make_pose(Vec3(0, 0, 0.02), Vec3::Zero())));
  const DepthImage img = layered_depth_image(m, ColumnGrid{0, 0, 0.001, 0.001, 1, 1});
  ASSERT_EQ(img.at(0, 0).size(), 2u);
  EXPECT_NEAR(img.at(0, 0)[1].first, 0.015, 1e-12);
}

TEST(BoxDecomposition, BoxIsOneExactBox) {
  const TriMesh m = make_box_mesh(Vec3(0.005, 0.01, 0.025), make_pose(Vec3(0.1, 0, 0), Vec3::Zero()));
  const CollisionGeometry g = decompose_into_boxes(m, 0.0007);
  ASSERT_EQ(g.boxes.size(), 1u);
  EXPECT_NEAR((g.boxes[0].half_extents_m - Vec3(0.005, 0.01, 0.025)).norm(), 0, 1e-12);
  EXPECT_NEAR((g.boxes[0].X_BP.translation() - Vec3(0.1, 0, 0)).norm(), 0, 1e-12);
}

TEST(BoxDecomposition, CylinderVolumeWithinCellError) {
  const double r = 0.01, h = 0.02;
  const TriMesh m = make_cylinder_mesh(r, h, 128);
  const CollisionGeometry g = decompose_into_boxes(m, 0.0005);
  const double v = std::numbers::pi * r * r * h;
  // the staircase error is a band of about half a cell around the circumference
  EXPECT_NEAR(total_volume(g), v, 2 * std::numbers::pi * r * 0.00025 * h);
  EXPECT_LT(g.boxes.size(), 100u);  // merged along the axis and across rows
}

TEST(BoxDecomposition, CacheReturnsTheSameGeometry) {
  const TriMesh m = make_cylinder_mesh(0.01, 0.02, 32);
  auto a = cached_decomposition(m, 0.001);
  auto b = cached_decomposition(m, 0.001);
  EXPECT_EQ(a.get(), b.get());
  EXPECT_NE(a.get(), cached_decomposition(m, 0.002).get());
}

TEST(BoxDecomposition, CacheFreesWhatNothingUsesOnceNewerEntriesArrive) {
  const TriMesh m = make_cylinder_mesh(0.01, 0.02, 24);
  std::weak_ptr<const CollisionGeometry> weak;
  {
    auto a = cached_decomposition(m, 0.0011);
    weak = a;
  }
  EXPECT_FALSE(weak.expired());  // among the recently used
  EXPECT_EQ(weak.lock().get(), cached_decomposition(m, 0.0011).get());
  for (int i = 0; i < 12; ++i) cached_decomposition(m, 0.0012 + 0.0001 * i);
  EXPECT_TRUE(weak.expired());  // no user, and a dozen newer entries
}

namespace {
// Distance from p to triangle abc by a route independent of the library's: the plane when
// the projection falls inside, else the nearest of the three edges.
double distance_to_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a).normalized();
  const Vec3 q = p - n * n.dot(p - a);
  auto side = [&](const Vec3& u, const Vec3& v) { return (v - u).cross(q - u).dot(n); };
  if (side(a, b) >= 0 && side(b, c) >= 0 && side(c, a) >= 0) return std::abs(n.dot(p - a));
  auto seg = [&](const Vec3& u, const Vec3& v) {
    const double t = std::clamp((p - u).dot(v - u) / (v - u).squaredNorm(), 0.0, 1.0);
    return (u + t * (v - u) - p).norm();
  };
  return std::min({seg(a, b), seg(b, c), seg(c, a)});
}
}  // namespace

TEST(BoxDecomposition, SurfaceNormalIsThatOfTheNearestTriangle) {
  // a fine cylinder: thin triangles, many equally near ones along shared edges
  const TriMesh m = make_cylinder_mesh(0.01, 0.02, 200);
  const CollisionGeometry g = decompose_into_boxes(m, 0.0005);
  ASSERT_TRUE(g.normals);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.012, 0.012);
  const double max_dist = 0.00075;
  int found = 0;
  for (int i = 0; i < 3000; ++i) {
    const Vec3 p(u(rng), u(rng), u(rng));
    double best = 1e300;
    for (const auto& t : m.triangles)
      best = std::min(best, distance_to_triangle(p, m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]));
    Vec3 n;
    const bool ok = g.normals->normal_at(p, max_dist, n);
    if (best < max_dist - 1e-9) {
      ASSERT_TRUE(ok) << i;
      // the normal must be that of a triangle at the least distance
      bool matches = false;
      for (const auto& t : m.triangles) {
        const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
        if (distance_to_triangle(p, a, b, c) > best + 1e-12) continue;
        if (((b - a).cross(c - a).normalized() - n).norm() < 1e-9) matches = true;
      }
      EXPECT_TRUE(matches) << i;
      ++found;
    } else if (best > max_dist + 1e-9) {
      EXPECT_FALSE(ok) << i;
    }
  }
  EXPECT_GT(found, 300);  // the sample reaches the surface often enough to mean something
}
