// The clearance of a finger pair at its closed pose (FCL): flat block fingers against the
// 30 mm cube at hand-set travels (distance, play and overlap known exactly), and imprints made
// with a given clearance, which must measure that clearance along the closing axis.
#include <gtest/gtest.h>

#include "fingerforge/clearance.hpp"
#include "fingerforge/finger_design.hpp"
#include "fingerforge/meshes.hpp"
#include "test_support.hpp"

using namespace ff;

namespace {

constexpr double kBisection_m = 2e-6;  // the measure's own tolerance is 1 µm
constexpr double kCurvedChord_m = 0.03e-3;  // a height-field imprint of a curved face, between nodes

const FingerClearance& of(const PairClearance& c, Side side) { return side == Side::Left ? c.left : c.right; }

// A zero-clearance imprint at its closed pose: both fingers touch the object, neither enters it
// (beyond `chord_m`, the height field's chord on curved faces).
void expect_touching(const GeneratedFingers& g, const std::string& what, double chord_m) {
  ASSERT_TRUE(g.clearance) << what;
  for (Side side : {Side::Left, Side::Right}) {
    EXPECT_TRUE(of(*g.clearance, side).intersects) << what << ' ' << to_string(side) << ": zero clearance touches";
    EXPECT_LE(of(*g.clearance, side).overlap_m, chord_m + kBisection_m) << what << ' ' << to_string(side) << ": overlaps";
  }
}

}  // namespace

// The cube scenario: open gap 40 mm around a 30 mm cube centred between the fingers, so each
// block finger touches it after 5 mm of travel.
TEST(Clearance, BlockFingersAgainstTheCubeMeasureGapPlayAndOverlap) {
  const Scenario s = load_scenario(test::scenario("cube"));
  const TriMesh cube = load_solid(s.object.mesh, "object");
  FingerPair pair = base_fingers(s);
  EXPECT_FALSE(closed_clearance(s, cube, pair)) << "base fingers define no closed pose";

  pair.closed_travel_m = 0.0035;  // 1.5 mm short of touching on each side
  auto c = closed_clearance(s, cube, pair);
  ASSERT_TRUE(c);
  for (Side side : {Side::Left, Side::Right}) {
    EXPECT_FALSE(of(*c, side).intersects) << to_string(side);
    EXPECT_NEAR(of(*c, side).distance_m, 0.0015, 1e-9) << to_string(side);
    ASSERT_TRUE(of(*c, side).play_m) << to_string(side);
    EXPECT_NEAR(*of(*c, side).play_m, 0.0015, kBisection_m) << to_string(side);
    // the nearest points lie on the cube's face and on the finger's face, 1.5 mm apart in x_T
    EXPECT_NEAR(std::abs(of(*c, side).p_TO_nearest.x()), 0.015, 1e-9) << to_string(side);
    EXPECT_NEAR(std::abs(of(*c, side).p_TF_nearest.x()), 0.0165, 1e-9) << to_string(side);
  }
  // the object 0.5 mm towards the right finger (+x_T): 2 mm on the left, 1 mm on the right
  pair.closed_shift_x_T_m = 0.0005;
  c = closed_clearance(s, cube, pair);
  EXPECT_NEAR(c->left.distance_m, 0.002, 1e-9);
  EXPECT_NEAR(c->right.distance_m, 0.001, 1e-9);
  EXPECT_NEAR(*c->left.play_m, 0.002, kBisection_m);
  EXPECT_NEAR(*c->right.play_m, 0.001, kBisection_m);

  pair.closed_shift_x_T_m = 0;
  pair.closed_travel_m = 0.0057;  // 0.7 mm into the cube on each side
  c = closed_clearance(s, cube, pair);
  for (Side side : {Side::Left, Side::Right}) {
    EXPECT_TRUE(of(*c, side).intersects) << to_string(side);
    EXPECT_NEAR(of(*c, side).overlap_m, 0.0007, kBisection_m) << to_string(side);
    EXPECT_FALSE(of(*c, side).play_m) << to_string(side);
  }
}

// An imprint made with clearance c leaves the object c of play along the closing axis where
// the object's faces are flat (cube, heatshield, bracket): the clearance is cut along x_F.
// Zero clearance: the surfaces touch and do not overlap. A curved face (the peg, R 10 mm) comes
// closer between the 0.5 mm height-field nodes, where the finger's facets cut the chord of the
// circle (on steep flanks h²/8R grows by 1/cos³ of the slope; 17 µm measured), never further.
TEST(Clearance, ImprintsMeasureTheClearanceTheyWereCutWith) {
  for (const char* name : {"cube", "heatshield", "bracket", "peg"}) {
    const Scenario s = load_scenario(test::scenario(name));
    const TriMesh object = load_solid(s.object.mesh, "object");
    const FingerMethod ifm = load_finger_method(Registry::global(), s, "ifm");
    for (double c_mm : {0.2, 0.5}) {
      const GeneratedFingers g = generate_fingers(ifm, s, object, {{"clearance", c_mm}});
      ASSERT_TRUE(g.clearance) << name;
      for (Side side : {Side::Left, Side::Right}) {
        const FingerClearance& f = of(*g.clearance, side);
        const std::string what = std::string(name) + ' ' + to_string(side) + " clearance " + std::to_string(c_mm);
        EXPECT_FALSE(f.intersects) << what;
        ASSERT_TRUE(f.play_m) << what;
        EXPECT_LE(*f.play_m, c_mm * 1e-3 + kBisection_m) << what;
        EXPECT_LE(f.distance_m, *f.play_m + 1e-9) << what;
        EXPECT_GE(*f.play_m, c_mm * 1e-3 - (std::string(name) == "peg" ? kCurvedChord_m : 1e-9)) << what;
      }
    }
    const GeneratedFingers g0 = generate_fingers(ifm, s, object, {{"clearance", 0.0}});
    expect_touching(g0, name, std::string(name) == "peg" ? kCurvedChord_m : 0.0);
  }
}

// A grasp 1.5 mm off the cube's centre along x_T: the coupled fingers close on the centred
// cube (the imprint pose shifts it 1.5 mm), so a zero-clearance imprint still just touches.
TEST(Clearance, AnOffCentreImprintIsMeasuredWithTheObjectCentred) {
  Scenario s = load_scenario(test::scenario("cube"));
  s.X_OT_nominal.translate(Vec3(0.0015, 0, 0));
  const TriMesh object = load_solid(s.object.mesh, "object");
  const FingerMethod ifm = load_finger_method(Registry::global(), s, "ifm");
  const GeneratedFingers g = generate_fingers(ifm, s, object, {{"clearance", 0.0}});
  expect_touching(g, "cube off centre", 0.0);
  EXPECT_NEAR(g.pair.closed_shift_x_T_m, 0.0015, 1e-9);  // the cube lies at −1.5 mm in x_T
}

