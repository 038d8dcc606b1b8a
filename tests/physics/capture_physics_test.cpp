// Capture physics on every engine: fingers whose slopes are steeper than friction push a part
// that arrives off its pose back onto it, as far as the slopes reach, and no further. Written
// from the mechanics: a part pressed onto a face inclined by θ to the closing axis's normal slides
// down it iff tan θ > μ (the grip presses it like gravity on an incline), and a part whose
// edge lands on a flat face feels no push across it.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "fingerforge/grasp.hpp"
#include "fingerforge/meshes.hpp"
#include "fingerforge/mesh_io.hpp"
#include "fingerforge/registry.hpp"
#include "engine_test.hpp"
#include "test_support.hpp"

using namespace ff;

namespace {

class CapturePhysics : public test::EngineTest {};

// Both fingers the same solid (the mount mirrors the right one).
FingerPair scad_pair(const test::TempDir& dir, const std::string& name, const std::string& code) {
  FingerPair f;
  f.left = f.right = test::scad_solid(dir, name, code);
  f.description = name;
  return f;
}

// Where the part ends along the TCP's y axis (mm) after a grasp offset by y_mm from the nominal
// (the hand moved by y_mm: a part left where it was ends at −y_mm in the hand's frame).
double final_y_mm(const GraspSimulator& sim, const Scenario& s, double y_mm) {
  const GraspRecord r = sim.run(s.X_OT_nominal * offset_pose(Vec3(0, y_mm * 1e-3, 0), Vec3::Zero()));
  EXPECT_TRUE(r.held()) << r.reason;
  return r.X_TO_final.translation().y() * 1e3;
}

}  // namespace

// The cube (30 mm, μ 0.4) between two 44 mm wide fingers, each with a pocket of the cube's
// face width (30 mm at its floor, 2 mm deep, running the finger's length) opening in 45°
// chamfers 2 mm wide: tan 45° = 1 > μ. A grasp offset by d < 2 mm lands the cube's edge on a
// chamfer, which pushes it back until its other edge meets the other chamfer: it ends centred
// (within 0.1 mm, along the offset). Offset by 3 mm, 1 mm beyond the funnel, the edge lands on
// the flat face outside it and the cube stays where it arrived. (1 mm beyond, not just beyond:
// Simbody's compliant layer, 1 mm of 10 MPa, lets an edge on a 0.5 mm strip sink 0.5 mm, down to
// the chamfer; ODE and Bullet leave the cube 2.5 mm off there as well.)
TEST_P(CapturePhysics, APocketWithAFunnelCentresABoxWithinItsReachAndNotBeyond) {
  test::TempDir dir;
  const Scenario s = load_scenario(test::scenario("cube"));
  const FingerPair pocket = scad_pair(dir, "pocket",
                                      "f = 2; difference() { translate([-10,-22,-50]) cube([10,44,50]);"
                                      " translate([0,0,-51]) linear_extrude(52)"
                                      " polygon([[0.01,-15-f-0.01],[-f,-15],[-f,15],[0.01,15+f+0.01]]); }");
  const GraspSimulator sim = simulator(s, pocket);
  for (double d : {1.0, 1.5, -1.5}) {
    SCOPED_TRACE(d);
    EXPECT_LE(std::abs(final_y_mm(sim, s, d)), 0.1) << "within the funnel's reach: pushed back to the middle";
  }
  EXPECT_NEAR(std::abs(final_y_mm(sim, s, 3.0)), 3.0, 0.1) << "beyond the funnel: the edge on the flat face, nothing pushes it";
}

// A peg (Ø 20 mm, μ 0.4) between two fingers with a vertical 120° V-groove (flanks inclined 30°,
// tan 30° = 0.58 > μ) 24 mm wide at the face: from anywhere on the flanks — offsets of 1 to 7 mm,
// where the peg touches the flanks 5 mm to each side of its axis — it slides to the bottom.
// The same groove 14 mm wide at the face: offset 3 mm, the peg's side meets the groove's rim
// 4 mm from its axis, where its own normal is inclined asin(4/10) = 23.6° (tan 0.44 > μ 0.3):
// it slides in off the rim. Offset 5 mm, it meets the rim 2 mm from its axis, at 11.5°
// (tan 0.20 < μ): wedged on the rims, it stays. At a rim two edges cross (the peg's top circle
// and the groove's edge), whose normal is neither face's: core leaves the part's edge sample
// there out (field_contacts.cpp), without which ODE held the peg 2.9 mm off on the rim.
namespace {
std::string v_groove(double half_width_mm) {
  const std::string a = std::to_string(half_width_mm);
  return "a = " + a + "; D = a * tan(30); difference() { translate([-16,-15,-50]) cube([16,30,50]);"
         " translate([0,0,-51]) linear_extrude(52) polygon([[0.01,-a],[-D,0],[0.01,a]]); }";
}
}  // namespace

TEST_P(CapturePhysics, APegSlidesToTheGroovesBottomFromAnywhereOnItsFlanks) {
  test::TempDir dir;
  Scenario s = load_scenario(test::scenario("peg"));
  s.material.mu_finger_object = 0.4;
  const GraspSimulator sim = simulator(s, scad_pair(dir, "wide-groove", v_groove(12)));
  for (double d : {1.0, 3.0, 5.0, 7.0}) {
    SCOPED_TRACE(d);
    EXPECT_LE(std::abs(final_y_mm(sim, s, d)), 0.3) << "tan 30° > μ: down the flank to the bottom";
  }
}

TEST_P(CapturePhysics, APegOnTheGroovesRimSlidesInIffTheRimIsSteeperThanFriction) {
  test::TempDir dir;
  Scenario s = load_scenario(test::scenario("peg"));
  s.material.mu_finger_object = 0.3;
  const GraspSimulator sim = simulator(s, scad_pair(dir, "narrow-groove", v_groove(7)));
  EXPECT_LE(std::abs(final_y_mm(sim, s, 3.0)), 0.3) << "on the rim at 23.6°, tan 0.44 > μ: it slides in";
  EXPECT_NEAR(std::abs(final_y_mm(sim, s, 5.0)), 5.0, 0.3) << "on the rims at 11.5°, tan 0.20 < μ: wedged";
}

// At μ 0.4 the rim's tan 0.44 is 9 % above friction. ODE bounds each friction direction of a
// sticking point alone (a box), so the box's corner lets the rim hold up to √2 μN: by default it
// keeps the peg 3 mm off, its points' friction at 0.57 of their normal force. With
// `friction_cone` Coulomb's passes bound such a point by its cone and the peg slides in; the
// setting costs 1.4–2.4× the time of a grasp (docs/engines.md), which is why it is off.
TEST(OdeFrictionCone, APegOnARimSteeperThanFrictionBy9PercentSlidesInWithTheCone) {
  test::TempDir dir;
  Scenario s = load_scenario(test::scenario("peg"));
  s.material.mu_finger_object = 0.4;
  const auto engine = Registry::global().create<Engine>("ode");
  const FingerPair groove = scad_pair(dir, "narrow-groove", v_groove(7));
  const GraspSimulator cone = test::simulator_for(*engine, s, groove, {{"friction_cone", "1"}});
  EXPECT_LE(std::abs(final_y_mm(cone, s, 3.0)), 0.3) << "on the rim at 23.6°, tan 0.44 > μ 0.4: it slides in";
  EXPECT_NEAR(std::abs(final_y_mm(cone, s, 5.0)), 5.0, 0.3) << "on the rims at 11.5°: wedged";
}

INSTANTIATE_TEST_SUITE_P(AllEngines, CapturePhysics, ::testing::ValuesIn(test::engine_names()), test::engine_param_name);
