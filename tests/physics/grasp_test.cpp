// The grasp protocol on every engine: pinch thresholds against 2μF vs mg, nominal grasps of
// the small scenarios, a concave object and a grooved finger, collisions, reproducibility.
#include <gtest/gtest.h>

#include "fingerforge/grasp.hpp"
#include "fingerforge/grasp_sets.hpp"
#include "fingerforge/meshes.hpp"
#include "fingerforge/mesh_io.hpp"
#include "fingerforge/record_io.hpp"
#include "fingerforge/registry.hpp"
#include "fingerforge/scad.hpp"
#include "engine_test.hpp"
#include "test_support.hpp"

using namespace ff;

namespace {

class EngineGrasp : public test::EngineTest {
 protected:
  using EngineTest::simulator;
  GraspSimulator simulator(const Scenario& s) const { return simulator(s, base_fingers(s)); }
};

bool same(const GraspRecord& a, const GraspRecord& b) {
  return a.outcome == b.outcome && a.reason == b.reason && a.steps == b.steps &&
         a.X_TO_final.matrix() == b.X_TO_final.matrix() && a.error_mm == b.error_mm;
}

}  // namespace

TEST_P(EngineGrasp, PinchHoldsWhenFrictionExceedsWeight) {
  // m = 50 g: mg = 0.49 N. 2 μ F = 1.6 N at F = 2 N, i.e. > 1.5 mg: must hold.
  Scenario s = load_scenario(test::scenario("cube"));
  s.gripper.force_N = 2.0;
  const GraspRecord r = simulator(s).nominal_record();
  EXPECT_TRUE(r.held()) << r.reason;
}

TEST_P(EngineGrasp, PinchSlipsWhenFrictionBelowWeight) {
  // 2 μ F = 0.2 N at F = 0.25 N, i.e. < 0.5 mg: must slip out.
  Scenario s = load_scenario(test::scenario("cube"));
  s.gripper.force_N = 0.25;
  const GraspRecord r = simulator(s).nominal_record();
  EXPECT_EQ(r.outcome, Outcome::Failure);
  EXPECT_EQ(r.reason_class(), reason::kDropped) << r.reason;
}

TEST_P(EngineGrasp, NominalCubeAndPegSucceed) {
  for (const char* name : {"cube", "peg", "stlbox"}) {
    SCOPED_TRACE(name);
    const Scenario s = load_scenario(test::scenario(name));
    const GraspSimulator sim = simulator(s);
    const GraspRecord r = sim.run(s.X_OT_nominal);
    EXPECT_EQ(r.outcome, Outcome::Success) << r.reason;
    // a part resting at its nominal pose, pinched symmetrically about the TCP, lifted and held,
    // does not move relative to the TCP: its final pose is the nominal grasp's (X_TO = X_OT⁻¹)
    const PoseDistance d = pose_distance(r.X_TO_final, s.X_OT_nominal.inverse());
    EXPECT_LT(d.linear_m, 0.2e-3) << "the part moved in the hand";
    EXPECT_LT(d.angular_rad, 0.2 * M_PI / 180) << "the part turned in the hand";
    int per_finger[2] = {0, 0};
    for (const Contact& c : r.contacts_at_hold) ++per_finger[(c.body_a == 3 || c.body_b == 3) ? 0 : 1];
    EXPECT_GE(per_finger[0], 1);
    EXPECT_GE(per_finger[1], 1);
    // flat faces on flat fingers: a manifold of several points, not a single one
    if (std::string(name) != "peg") {
      EXPECT_GE(r.contacts_at_hold.size(), 4u);
    }
  }
}

TEST_P(EngineGrasp, GraspIntoTheFixtureIsACollision) {
  const Scenario s = load_scenario(test::scenario("cube"));
  const GraspRecord r = simulator(s).run(s.X_OT_nominal * offset_pose(Vec3(0, 0, 0.012), Vec3::Zero()));
  EXPECT_EQ(r.outcome, Outcome::Failure);
  EXPECT_EQ(r.reason_class(), reason::kCollision) << r.reason;
}

TEST_P(EngineGrasp, GripperStartingInsideTheObjectIsCollisionInitially) {
  const Scenario s = load_scenario(test::scenario("cube"));
  // 30 mm sideways and 12 mm deeper, the open left finger starts inside the cube
  const GraspRecord r = simulator(s).run(s.X_OT_nominal * offset_pose(Vec3(0.030, 0, 0.012), Vec3::Zero()));
  EXPECT_EQ(r.reason_class(), reason::kCollisionInitially) << r.reason;
}

TEST_P(EngineGrasp, GraspBesideTheObjectMisses) {
  const Scenario s = load_scenario(test::scenario("cube"));
  const GraspRecord r = simulator(s).run(s.X_OT_nominal * offset_pose(Vec3(0, 0.05, 0), Vec3::Zero()));
  EXPECT_EQ(r.reason_class(), reason::kMissed) << r.reason;
}

TEST_P(EngineGrasp, SameGraspTwiceGivesIdenticalRecords) {
  const Scenario s = load_scenario(test::scenario("cube"));
  const GraspSimulator sim = simulator(s);
  const Pose X = s.X_OT_nominal * offset_pose(Vec3(0.002, -0.001, 0.001), Vec3(0, 0, 0.1));
  const GraspRecord a = sim.run(X), b = sim.run(X);
  EXPECT_TRUE(same(a, b));
  EXPECT_TRUE(a.held()) << a.reason;
}

TEST_P(EngineGrasp, BatchIsIdenticalWithOneAndTwoThreads) {
  const Scenario s = load_scenario(test::scenario("cube"));
  const GraspSimulator sim = simulator(s);
  PerturbationSpec spec = s.quality.evaluation;
  // A compliant-contact engine takes seconds per grasp (docs/engines.md): a shorter batch
  // still runs on both thread counts and must match grasp for grasp.
  const bool slow = engine_has("compliant-contact");
  spec.grasps = slow ? 8 : 40;
  std::vector<Pose> grasps;
  for (const auto& g : perturbed_grasps(s.X_OT_nominal, spec, 99)) grasps.push_back(g.X_OT);
  const auto one = sim.run_batch(grasps, 1), two = sim.run_batch(grasps, 2);
  ASSERT_EQ(one.size(), two.size());
  int held = 0;
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_TRUE(same(one[i], two[i])) << "grasp " << i;
    held += one[i].held();
  }
  EXPECT_GT(2 * held, spec.grasps);  // ±3 mm, ±8° on a 30 mm cube: most grasps hold
}

// A batch run before the nominal grasp simulates the nominal within it and classifies its held
// grasps afterwards (GraspSimulator::run_batch): its records, and the nominal's, are those of the
// batch run after the nominal — also when the nominal fails and no grasp can be aligned.
TEST_P(EngineGrasp, BatchBeforeTheNominalGivesTheRecordsOfTheBatchAfterIt) {
  Scenario s = load_scenario(test::scenario("cube"));
  PerturbationSpec spec = s.quality.evaluation;
  spec.grasps = engine_has("compliant-contact") ? 1 : 12;  // Simbody: seconds per grasp
  std::vector<Pose> grasps;
  for (const auto& g : perturbed_grasps(s.X_OT_nominal, spec, 5)) grasps.push_back(g.X_OT);
  for (const bool nominal_misses : {false, true}) {
    SCOPED_TRACE(nominal_misses ? "the nominal grasp misses" : "the nominal grasp holds");
    if (nominal_misses) s.X_OT_nominal = s.X_OT_nominal * offset_pose(Vec3(0, 0.06, 0), Vec3::Zero());
    const auto model = std::make_shared<const GraspModel>(compile_model(s, base_fingers(s)));
    const GraspSimulator after(*engine_, model, s.engine.settings), before(*engine_, model, s.engine.settings);
    const GraspRecord nominal_first = after.nominal_record();
    const auto expected = after.run_batch(grasps, 2);
    const auto records = before.run_batch(grasps, 2);
    EXPECT_TRUE(same(before.nominal_record(), nominal_first));
    EXPECT_EQ(before.expected_pose().has_value(), !nominal_misses);
    ASSERT_EQ(records.size(), expected.size());
    int held = 0;
    for (std::size_t i = 0; i < records.size(); ++i) {
      EXPECT_TRUE(same(records[i], expected[i]) && records[i].error_deg == expected[i].error_deg)
          << "grasp " << i << ": " << to_string(records[i].outcome) << " '" << records[i].reason << "' against "
          << to_string(expected[i].outcome) << " '" << expected[i].reason << "'";
      held += records[i].held();
    }
    EXPECT_GT(held, 0);  // classified afterwards: there must be held grasps to classify
  }
}

// Worlds reset grasp after grasp (WorldReuse::Pooled, the default) give exactly the records of a
// world made for each grasp (sdk/engine.hpp, World::reset): whole records, timings aside, of a
// batch on 2 threads, and of the same batch in reverse order on 1 thread, so that each world has
// run other grasps before — held ones and a miss beside the object.
TEST_P(EngineGrasp, WorldsResetForTheNextGraspGiveTheRecordsOfNewWorlds) {
  const Scenario s = load_scenario(test::scenario("cube"));
  const auto model = std::make_shared<const GraspModel>(compile_model(s, base_fingers(s)));
  const GraspSimulator fresh(*engine_, model, s.engine.settings, WorldReuse::FreshPerGrasp);
  const GraspSimulator pooled(*engine_, model, s.engine.settings, WorldReuse::Pooled);
  PerturbationSpec spec = s.quality.evaluation;
  spec.grasps = engine_has("compliant-contact") ? 3 : 10;
  std::vector<Pose> grasps;
  for (const auto& g : perturbed_grasps(s.X_OT_nominal, spec, 7)) grasps.push_back(g.X_OT);
  grasps.insert(grasps.begin() + 1, s.X_OT_nominal * offset_pose(Vec3(0, 0.06, 0), Vec3::Zero()));  // beside: a miss
  auto lines = [](std::vector<GraspRecord> records) {
    std::vector<std::string> out;
    for (GraspRecord& r : records) {
      r.wall_ms = 0;
      out.push_back(record_to_json_line(r));
    }
    return out;
  };
  const std::vector<GraspRecord> fresh_records = fresh.run_batch(grasps, 2);
  const std::vector<std::string> want = lines(fresh_records);
  EXPECT_EQ(fresh.grasp_worlds_made(), grasps.size() + 1) << "a world per grasp and the nominal one";
  EXPECT_EQ(lines(pooled.run_batch(grasps, 2)), want);
  std::vector<Pose> reversed(grasps.rbegin(), grasps.rend());
  std::vector<std::string> back = lines(pooled.run_batch(reversed, 1));
  std::reverse(back.begin(), back.end());
  EXPECT_EQ(back, want);
  EXPECT_LE(pooled.grasp_worlds_made(), 2u) << "each of the 2 threads should have reused one world";
  int held = 0, missed = 0;
  for (const GraspRecord& r : fresh_records) {
    held += r.held();
    missed += r.reason_class() == reason::kMissed;
  }
  EXPECT_GE(held, 2);
  EXPECT_EQ(missed, 1);
}

TEST_P(EngineGrasp, ConcaveUChannelWithFlatFingers) {
  // A U-channel (concave: decomposed into several boxes) pinched across one wall.
  test::TempDir dir;
  Scenario s = load_scenario(test::scenario("cube"));
  const TriMesh u = test::scad_solid(dir, "uchannel",
                               "difference() { translate([-15,-15,0]) cube([30,30,25]); translate([-12,-16,3]) cube([24,32,30]); }");
  test::write_text(dir / "u.stl", "");
  write_stl(dir / "u.stl", u);
  s.object.mesh = dir / "u.stl";
  s.gripper.stroke_m = 0.02;
  // TCP in the middle of the left wall (x = −13.5 mm), 15 mm up, closing along x
  s.X_OT_nominal = make_pose(Vec3(-0.0135, 0, 0.017), Vec3(std::numbers::pi, 0, 0));
  const GraspSimulator sim = simulator(s);
  const GraspRecord r = sim.run(s.X_OT_nominal);
  EXPECT_EQ(r.outcome, Outcome::Success) << r.reason;
  const GraspRecord off = sim.run(s.X_OT_nominal * offset_pose(Vec3(0, 0.004, 0), Vec3::Zero()));
  EXPECT_TRUE(off.held()) << off.reason;
}

TEST_P(EngineGrasp, VGrooveFingersHoldThePegInTheGroove) {
  // Fingers with a vertical 90° V-groove (concave, decomposed into many parts) grasp the peg
  // at the nominal pose and 3 mm off across the groove: it must hold, seated in both grooves
  // (each groove is 14 mm wide at the face, so the peg axis stays within ±4 mm of its centre).
  test::TempDir dir;
  const Scenario s = load_scenario(test::scenario("peg"));
  const std::string vfinger =
      "difference() { translate([-10,-10,-50]) cube([10,20,50]);"
      " translate([0,0,-51]) rotate([0,0,45]) translate([-5,-5,0]) cube([10,10,52]); }";
  TriMesh v = test::scad_solid(dir, "vfinger", vfinger);
  FingerPair vv;
  vv.left = vv.right = v;
  vv.description = "v-groove";
  const GraspSimulator sim = simulator(s, vv);
  EXPECT_EQ(sim.nominal_record().outcome, Outcome::Success) << sim.nominal_record().reason;
  for (double dy : {-0.003, 0.003}) {
    SCOPED_TRACE(dy);
    const GraspRecord r = sim.run(s.X_OT_nominal * offset_pose(Vec3(0, dy, 0), Vec3::Zero()));
    ASSERT_TRUE(r.held()) << r.reason;
    EXPECT_LT(std::abs(r.X_TO_final.translation().y()), 0.004);
    int per_finger[2] = {0, 0};
    for (const Contact& c : r.contacts_at_hold) ++per_finger[(c.body_a == 3 || c.body_b == 3) ? 0 : 1];
    EXPECT_GE(per_finger[0], 1);
    EXPECT_GE(per_finger[1], 1);
  }
}

INSTANTIATE_TEST_SUITE_P(AllEngines, EngineGrasp, ::testing::ValuesIn(test::engine_names()), test::engine_param_name);
