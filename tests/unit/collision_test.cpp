// Layered depth images and the box decomposition, against shapes with known answers.
#include <gtest/gtest.h>

#include <numbers>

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
