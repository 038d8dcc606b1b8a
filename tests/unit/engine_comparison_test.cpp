// Comparing engines grasp by grasp (fingerforge/engine_comparison.hpp) and the sweep helpers the
// commands share (grasp_sets.hpp): on hand-made records whose answers are known.
#include <gtest/gtest.h>

#include <cmath>

#include "fingerforge/engine_comparison.hpp"
#include "fingerforge/grasp_sets.hpp"

using namespace ff;

namespace {

GraspRecord record(Outcome o, const Vec3& p_TO_m = Vec3::Zero(), double turn_deg = 0) {
  GraspRecord r;
  r.outcome = o;
  r.X_TO_final = Pose::Identity();
  r.X_TO_final.translation() = p_TO_m;
  r.X_TO_final.linear() = Eigen::AngleAxisd(turn_deg * 3.14159265358979323846 / 180, Vec3::UnitZ()).toRotationMatrix();
  return r;
}

}  // namespace

// Two engines over five grasps: the confusion table counts each pair of outcomes once, the
// agreement is its diagonal, and only grasps both held give a pose difference.
TEST(EngineComparison, PairCountsConfusionAgreementAndPoseDifferences) {
  EngineRun a, b;
  a.records = {record(Outcome::Success), record(Outcome::Misaligned, Vec3(0.002, 0, 0)), record(Outcome::Failure),
               record(Outcome::Success, Vec3::Zero(), 3), record(Outcome::Success)};
  b.records = {record(Outcome::Success, Vec3(0, 0.001, 0)), record(Outcome::Success), record(Outcome::Failure),
               record(Outcome::Success), record(Outcome::Failure)};
  a.by_reading = {{Outcome::Success, Outcome::Misaligned, Outcome::Failure, Outcome::Success, Outcome::Success},
                  {Outcome::Success, Outcome::Success, Outcome::Failure, Outcome::Success, Outcome::Success}};
  b.by_reading = {{Outcome::Success, Outcome::Success, Outcome::Failure, Outcome::Failure, Outcome::Failure},
                  {Outcome::Success, Outcome::Success, Outcome::Failure, Outcome::Failure, Outcome::Success}};
  const EnginePair p = compare_pair(a, b);
  EXPECT_EQ(p.grasps, 5u);
  EXPECT_EQ(p.same, 3);  // all but grasps 2 and 5
  EXPECT_DOUBLE_EQ(p.same_pct(), 60.0);
  EXPECT_EQ(p.confusion[0][0], 2);  // success / success
  EXPECT_EQ(p.confusion[1][0], 1);  // misaligned on a, success on b
  EXPECT_EQ(p.confusion[0][1], 0);
  EXPECT_EQ(p.confusion[2][2], 1);
  EXPECT_EQ(p.confusion[0][2], 1);  // success on a, dropped on b
  int total = 0;
  for (const auto& row : p.confusion)
    for (int n : row) total += n;
  EXPECT_EQ(total, 5);
  ASSERT_EQ(p.pose_difference_mm.size(), 3u);  // grasps 1, 2 and 4 were held by both (5 by a only)
  EXPECT_NEAR(p.pose_difference_mm[0], 1.0, 1e-9);
  EXPECT_NEAR(p.pose_difference_mm[1], 2.0, 1e-9);
  EXPECT_NEAR(p.pose_difference_mm[2], 0.0, 1e-9);
  EXPECT_NEAR(p.pose_difference_deg[0], 0.0, 1e-9);
  EXPECT_NEAR(p.pose_difference_deg[2], 3.0, 1e-9);
  ASSERT_EQ(p.same_pct_by_reading.size(), 2u);
  EXPECT_DOUBLE_EQ(p.same_pct_by_reading[0], 40.0);
  EXPECT_DOUBLE_EQ(p.same_pct_by_reading[1], 80.0);
}

TEST(EngineComparison, QuantileByNearestRank) {
  EXPECT_EQ(quantile({}, 0.5), 0.0);
  EXPECT_EQ(quantile({3, 1, 2}, 0.5), 2.0);
  EXPECT_EQ(quantile({5, 1, 4, 2, 3}, 0.0), 1.0);
  EXPECT_EQ(quantile({5, 1, 4, 2, 3}, 1.0), 5.0);
  // 0.95 of 20 values: rank round(0.95 · 19) = 18, the 19th smallest
  std::vector<double> v;
  for (int i = 1; i <= 20; ++i) v.push_back(i);
  EXPECT_EQ(quantile(v, 0.95), 19.0);
}

// The compare plot's moving window: ±half samples, clipped at the sweep's ends.
TEST(EngineComparison, WindowedSuccessClipsAtTheEnds) {
  const Outcome S = Outcome::Success, M = Outcome::Misaligned;
  const std::vector<double> w = windowed_success_pct({S, S, M, M, M, S}, 1);
  ASSERT_EQ(w.size(), 6u);
  EXPECT_DOUBLE_EQ(w[0], 100.0);        // samples 0, 1
  EXPECT_NEAR(w[1], 200.0 / 3, 1e-12);  // 0, 1, 2
  EXPECT_NEAR(w[2], 100.0 / 3, 1e-12);  // 1, 2, 3
  EXPECT_DOUBLE_EQ(w[3], 0.0);          // 2, 3, 4
  EXPECT_NEAR(w[4], 100.0 / 3, 1e-12);  // 3, 4, 5
  EXPECT_DOUBLE_EQ(w[5], 50.0);         // 4, 5
  EXPECT_TRUE(windowed_success_pct({}, 5).empty());
}

TEST(GraspSets, EveryKthSampleOfEachAxisAndAxisUnits) {
  SweepAxis x{"x", -0.002, 0.001, 0.002}, thz{"thz", 0, 0.1, 0.3};
  const auto all = sweep_grasps(Pose::Identity(), {x, thz});
  ASSERT_EQ(all.size(), 9u);  // 5 + 4
  const auto kept = every_kth_per_axis(all, 2);
  ASSERT_EQ(kept.size(), 5u);  // x: samples 0, 2, 4; thz: 0, 2
  EXPECT_EQ(kept[0].axis, "x");
  EXPECT_NEAR(kept[1].offset, 0.0, 1e-9);  // mm
  EXPECT_NEAR(kept[2].offset, 2.0, 1e-9);
  EXPECT_EQ(kept[3].axis, "thz");
  EXPECT_NEAR(kept[4].offset, 0.2 * 180 / 3.14159265358979323846, 1e-9);  // deg
  EXPECT_EQ(every_kth_per_axis(all, 1).size(), all.size());
  EXPECT_TRUE(angular_axis("thy"));
  EXPECT_FALSE(angular_axis("z"));
  EXPECT_EQ(axis_unit("thx"), "deg");
  EXPECT_EQ(axis_unit("y"), "mm");
}
