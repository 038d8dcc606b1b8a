// The alignment test with free axes (fingerforge/alignment_criterion.hpp), against poses whose
// errors are known by construction: offsets along and rotations about the TCP axes.
#include <gtest/gtest.h>

#include <cmath>

#include "fingerforge/alignment_criterion.hpp"

namespace {

using namespace ff;

constexpr double kDeg = M_PI / 180.0;

Mat3 rot(int axis, double deg) { return Eigen::AngleAxisd(deg * kDeg, Vec3::Unit(axis)).toRotationMatrix(); }

// An expected pose that is not the identity, so that frame mix-ups show.
Pose expected_pose() {
  Pose X = Pose::Identity();
  X.linear() = (Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized())).toRotationMatrix();
  X.translation() = Vec3(0.01, -0.02, 0.03);
  return X;
}

// The expected pose moved by p_T (m) and then turned by R_T, both in the TCP frame.
Pose moved(const Vec3& p_T, const Mat3& R_T) {
  Pose X = expected_pose();
  X.translation() += p_T;
  X.linear() = R_T * X.linear();
  return X;
}

FreeAxes free_of(std::initializer_list<const char*> names) {
  FreeAxes f;
  for (const char* n : names) f.axis[tcp_axis_index(n)] = true;
  return f;
}

TEST(AlignmentCriterion, StrictIsTheFullDistanceAndAngle) {
  const Pose X = moved(Vec3(0.003, 0.004, 0), rot(0, 10) * rot(1, 20));
  const AlignmentError e = alignment_error(expected_pose(), X, FreeAxes{});
  EXPECT_NEAR(e.mm, 5.0, 1e-9);
  const double full = Eigen::AngleAxisd(rot(0, 10) * rot(1, 20)).angle() / kDeg;
  EXPECT_NEAR(e.deg, full, 1e-9);
}

TEST(AlignmentCriterion, FreeTranslationIsTheDistanceFromTheFreeLine) {
  const Pose X = moved(Vec3(0.001, 0.005, -0.002), Mat3::Identity());
  EXPECT_NEAR(alignment_error(expected_pose(), X, free_of({"y"})).mm, std::sqrt(5.0), 1e-9);
  EXPECT_NEAR(alignment_error(expected_pose(), X, free_of({"y", "z"})).mm, 1.0, 1e-9);
  EXPECT_NEAR(alignment_error(expected_pose(), X, free_of({"x", "y", "z"})).mm, 0.0, 1e-12);
  EXPECT_NEAR(alignment_error(expected_pose(), X, free_of({"thy"})).mm, std::sqrt(30.0), 1e-9);  // rotations do not free positions
}

TEST(AlignmentCriterion, OneFreeRotationLeavesTheSwingOfThatAxis) {
  // any turn about y, then 3° about x: the y axis itself has turned 3° (whatever came first)
  for (double twist : {0.0, 30.0, -75.0, 170.0}) {
    EXPECT_NEAR(alignment_error(expected_pose(), moved(Vec3::Zero(), rot(1, twist) * rot(0, 3)), free_of({"thy"})).deg, 3.0, 1e-9)
        << twist;
    EXPECT_NEAR(alignment_error(expected_pose(), moved(Vec3::Zero(), rot(0, 3) * rot(1, twist)), free_of({"thy"})).deg, 3.0, 1e-9)
        << twist;
  }
  EXPECT_NEAR(alignment_error(expected_pose(), moved(Vec3::Zero(), rot(1, 40)), free_of({"thy"})).deg, 0.0, 1e-9);
  EXPECT_NEAR(alignment_error(expected_pose(), moved(Vec3::Zero(), rot(2, 40)), free_of({"thy"})).deg, 40.0, 1e-9);
}

TEST(AlignmentCriterion, TwoFreeRotationsLeaveTheTurnAboutTheThird) {
  const FreeAxes f = free_of({"thx", "thy"});
  EXPECT_NEAR(alignment_error(expected_pose(), moved(Vec3::Zero(), rot(2, 7)), f).deg, 7.0, 1e-9);
  EXPECT_NEAR(alignment_error(expected_pose(), moved(Vec3::Zero(), rot(0, 25)), f).deg, 0.0, 1e-9);
  EXPECT_NEAR(alignment_error(expected_pose(), moved(Vec3::Zero(), rot(1, -25)), f).deg, 0.0, 1e-9);
  EXPECT_NEAR(alignment_error(expected_pose(), moved(Vec3::Zero(), rot(0, 25) * rot(1, 10)), free_of({"thx", "thy", "thz"})).deg, 0.0,
              1e-12);
}

TEST(AlignmentCriterion, FreeAxesNeverRaiseTheError) {
  // random poses: every set of free axes gives at most the strict error
  std::srand(7);
  auto u = [] { return 2.0 * std::rand() / RAND_MAX - 1.0; };
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 w(u(), u(), u());
    const Pose X = moved(Vec3(u(), u(), u()) * 0.01, Eigen::AngleAxisd(w.norm() * 2.5, w.normalized()).toRotationMatrix());
    const AlignmentError strict = alignment_error(expected_pose(), X, FreeAxes{});
    for (int mask = 1; mask < 64; ++mask) {
      FreeAxes f;
      for (int i = 0; i < 6; ++i) f.axis[i] = (mask >> i) & 1;
      const AlignmentError e = alignment_error(expected_pose(), X, f);
      EXPECT_LE(e.mm, strict.mm + 1e-9) << f.text();
      EXPECT_LE(e.deg, strict.deg + 1e-9) << f.text();
    }
  }
}

TEST(AlignmentCriterion, AxisErrorsAreThePartsAlongAndAboutEachAxis) {
  const auto e = axis_errors(expected_pose(), moved(Vec3(-0.002, 0.0005, 0.004), rot(2, -12)));
  EXPECT_NEAR(e[0], 2.0, 1e-9);
  EXPECT_NEAR(e[1], 0.5, 1e-9);
  EXPECT_NEAR(e[2], 4.0, 1e-9);
  EXPECT_NEAR(e[3], 0.0, 1e-9);
  EXPECT_NEAR(e[4], 0.0, 1e-9);
  EXPECT_NEAR(e[5], 12.0, 1e-9);
}

TEST(AlignmentCriterion, ReadingsWeighAndCompareAsTheyDeclare) {
  AlignmentSpec spec;  // the paper: 1/mm, 0.25/deg, < 1
  spec.free = free_of({"z"});
  const AlignmentReading paper = alignment_criterion(spec);
  EXPECT_FALSE(paper.aligned(AlignmentError{0.5, 4.0}));   // 4° · 0.25 = 1, not < 1
  EXPECT_TRUE(paper.aligned(AlignmentError{0.5, 3.9}));
  EXPECT_FALSE(paper.aligned(AlignmentError{1.0, 0.0}));
  spec.weights = "code";
  const AlignmentReading code = alignment_criterion(spec);
  EXPECT_TRUE(code.aligned(AlignmentError{1.0, 1.0}));    // ≤ 1
  EXPECT_FALSE(code.aligned(AlignmentError{0.5, 1.01}));  // 1/deg
  const auto r = alignment_readings(spec);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].name, "strict");
  EXPECT_FALSE(r[0].free.any());
  EXPECT_EQ(r[1].name, "free");
  EXPECT_EQ(r[1].free.text(), "z");
  EXPECT_EQ(r[2].name, "code");
  EXPECT_EQ(spec.free.text(), "z");
  EXPECT_EQ(alignment_readings(AlignmentSpec{}).size(), 2u);  // no free axes: strict and code only
  // a grasp 5 mm off along the free axis and 0.5 mm across it: aligned with z free, not strictly
  const Pose X = moved(Vec3(0.0005, 0, 0.005), Mat3::Identity());
  EXPECT_TRUE(r[1].aligned(expected_pose(), X));
  EXPECT_FALSE(r[0].aligned(expected_pose(), X));
}

}  // namespace

namespace {

TEST(AlignmentCriterion, PositionIsMeasuredAtTheReferencePoint) {
  // the object turned 10° about the TCP's z axis through its point p_OR: that point did not move
  const Vec3 p_OR(0.0, 0.0, 0.05);  // 50 mm from the object's origin, along its z
  const Pose X_TO_e = expected_pose();
  const Vec3 p_TR = X_TO_e * p_OR;
  Pose X_TO_f = X_TO_e;
  X_TO_f.linear() = rot(2, 10) * X_TO_e.linear();
  X_TO_f.translation() = p_TR - X_TO_f.linear() * p_OR;
  EXPECT_NEAR(alignment_error(X_TO_e, X_TO_f, FreeAxes{}, p_OR).mm, 0.0, 1e-9);
  EXPECT_NEAR(alignment_error(X_TO_e, X_TO_f, FreeAxes{}, p_OR).deg, 10.0, 1e-9);
  // at the origin, 50 mm away, the same turn moves it along a chord: 2·r·sin 5°, r its distance
  // from the turn's axis (the TCP z line through the reference point)
  const Vec3 d_T = X_TO_e.linear() * -p_OR;
  const double r_mm = std::hypot(d_T.x(), d_T.y()) * 1e3;
  EXPECT_GT(r_mm, 10.0);
  EXPECT_NEAR(alignment_error(X_TO_e, X_TO_f, FreeAxes{}).mm, 2 * r_mm * std::sin(5 * kDeg), 1e-9);
  EXPECT_NEAR(axis_errors(X_TO_e, X_TO_f, p_OR)[0] + axis_errors(X_TO_e, X_TO_f, p_OR)[1], 0.0, 1e-9);
  AlignmentSpec spec;
  spec.p_OR = p_OR;
  for (const AlignmentReading& r : alignment_readings(spec)) EXPECT_NEAR(r.error(X_TO_e, X_TO_f).mm, 0.0, 1e-9) << r.name;
}

}  // namespace
