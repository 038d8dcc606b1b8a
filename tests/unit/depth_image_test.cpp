// Layered depth images against shapes with known answers.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <numbers>
#include <random>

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

