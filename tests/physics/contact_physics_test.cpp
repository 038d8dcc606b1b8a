// Contact geometry against mechanics, on every engine: what finger shapes exist for. A V-groove
// centres a peg iff its flanks are steeper than the friction angle; a thin wall is held by flat
// fingers at small tilts iff 2μF > mg; an object pressed into its own imprint feels exactly
// the pressing force back. Written from the mechanics, not from the implementation.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "fingerforge/field_contacts.hpp"
#include "fingerforge/grasp.hpp"
#include "fingerforge/meshes.hpp"
#include "fingerforge/mesh_io.hpp"
#include "fingerforge/registry.hpp"
#include "engine_test.hpp"
#include "test_support.hpp"

using namespace ff;

namespace {

constexpr double kDeg = std::numbers::pi / 180;

class ContactPhysics : public test::EngineTest {};

TriMesh scad_solid(const test::TempDir& dir, const std::string& name, const std::string& code) {
  const auto file = dir / (name + ".scad");
  test::write_text(file, code);
  return load_solid(file, name);
}

std::string num(double v) { return std::to_string(v); }

}  // namespace

// A peg (Ø 20 mm) between two fingers with a vertical V-groove, 3 mm off across the groove.
// Each flank is inclined by θ to the finger's face (its normal makes θ with the closing axis),
// so the grip presses the peg onto it like gravity onto an incline of slope θ: the two flank
// contacts each need a friction force N·tanθ along the flank to keep the peg off-centre. So
// at tanθ > μ it must slide to the groove's bottom, and at tanθ < μ it is wedged where it first
// touched and stays 3 mm off. θ = 30° (tan 0.58); μ = 0.4 slides, μ = 0.8 stays. The groove is
// 24 mm wide at the face: the peg touches the flanks (5 mm + 3 mm off the middle), never the
// rims.
namespace {
constexpr double kGrooveTheta = 30 * kDeg;
FingerPair v_groove_fingers(const test::TempDir& dir) {
  const double W = 12, D = W * std::tan(kGrooveTheta), y1 = (D + 1) / std::tan(kGrooveTheta);
  const std::string vfinger = "difference() { translate([-16,-15,-50]) cube([16,30,50]);"
                              " translate([0,0,-51]) linear_extrude(52) polygon([[1," + num(-y1) + "],[" + num(-D) +
                              ",0],[1," + num(y1) + "]]); }";
  FingerPair vv;
  vv.left = vv.right = scad_solid(dir, "vfinger", vfinger);
  vv.description = "v-groove 30°";
  return vv;
}
// How far the peg, started 3 mm off across the groove, ends from its bottom (mm).
double peg_offset_after_grasp_mm(const GraspSimulator& sim, const Scenario& s) {
  const GraspRecord r = sim.run(s.X_OT_nominal * offset_pose(Vec3(0, 0.003, 0), Vec3::Zero()));
  EXPECT_TRUE(r.held()) << r.reason;
  return std::abs(r.X_TO_final.translation().y()) * 1e3;
}
}  // namespace

TEST_P(ContactPhysics, VGrooveCentresThePegIffTheFlankIsSteeperThanFriction) {
  test::TempDir dir;
  const FingerPair vv = v_groove_fingers(dir);
  for (double mu : {0.4, 0.8}) {
    SCOPED_TRACE(mu);
    Scenario s = load_scenario(test::scenario("peg"));
    s.material.mu_finger_object = mu;
    const double y_mm = peg_offset_after_grasp_mm(simulator(s, vv), s);
    if (std::tan(kGrooveTheta) > mu) {
      EXPECT_LE(y_mm, 0.3) << "the peg should slide to the groove's bottom";
    } else {
      EXPECT_NEAR(y_mm, 3.0, 0.3) << "the peg is wedged: friction holds it where it first touched";
    }
  }
}

// ODE's direct solver bounds friction by μ times each contact's normal force in the problem
// without friction; in a wedge friction itself raises the normal forces, so that bound is too
// small. The ODE plugin re-solves a step until Coulomb's law holds (`coulomb_solves`, default
// 4): with one solve per step the wedged peg (μ = 0.8 > tan 30°, it must stay 3 mm off) is
// not held where it touched. The setting exists for speed studies (docs/performance.md).
TEST(OdeCoulombSolves, OneSolvePerStepLetsTheWedgedPegSlide) {
  test::TempDir dir;
  const FingerPair vv = v_groove_fingers(dir);
  const auto engine = Registry::global().create<Engine>("ode");
  Scenario s = load_scenario(test::scenario("peg"));
  s.material.mu_finger_object = 0.8;
  auto offset_mm = [&](const std::map<std::string, std::string>& settings) {
    return peg_offset_after_grasp_mm(GraspSimulator(*engine, std::make_shared<const GraspModel>(compile_model(s, vv)), settings), s);
  };
  const double resolved = offset_mm({}), once = offset_mm({{"coulomb_solves", "1"}});
  EXPECT_NEAR(resolved, 3.0, 0.3) << "re-solved until Coulomb's law holds: wedged where it first touched";
  EXPECT_LT(once, 2.5) << "one solve per step: the pyramid's bound lets the wedged peg slide";
}

// A 2 mm wall, 50 g, standing on the plate, pinched on its faces by flat block fingers whose
// faces are tilted against it by 0°, 4° and 8° about the approach axis and about the jaw axis.
// At F = 2 N and μ = 0.4 the friction capacity 2μF = 1.6 N is over three times the weight
// 0.49 N: held, slipping at most 1 mm, at every tilt. At μ = 0.05 (2μF = 0.2 N < mg) it drops.
TEST_P(ContactPhysics, ThinWallIsHeldAtSmallTiltsIffFrictionExceedsWeight) {
  test::TempDir dir;
  Scenario s = load_scenario(test::scenario("peg"));
  const TriMesh wall = scad_solid(dir, "wall", "translate([-1,-20,0]) cube([2,40,40]);");
  write_stl(dir / "wall.stl", wall);
  s.object.mesh = dir / "wall.stl";
  s.object.mass_kg = 0.05;
  s.gripper.force_N = 2.0;
  s.material.mu_finger_object = 0.4;
  FingerPair flat = base_fingers(s);
  const bool slow = engine_has("compliant-contact");
  std::vector<Vec3> tilts{Vec3::Zero(), Vec3(0, 0, 4 * kDeg), Vec3(0, 0, 8 * kDeg), Vec3(0, 4 * kDeg, 0), Vec3(0, 8 * kDeg, 0)};
  if (slow) tilts = {Vec3::Zero(), Vec3(0, 0, 8 * kDeg), Vec3(0, 8 * kDeg, 0)};  // seconds per grasp: the extremes
  {
    const GraspSimulator sim = simulator(s, flat);
    for (const Vec3& w : tilts) {
      SCOPED_TRACE(w.transpose() / kDeg);
      const GraspRecord r = sim.run(s.X_OT_nominal * offset_pose(Vec3::Zero(), w));
      ASSERT_TRUE(r.held()) << r.reason;
      EXPECT_LE(r.slip_m, 0.001);
    }
  }
  s.material.mu_finger_object = 0.05;
  const GraspRecord r = simulator(s, flat).run(s.X_OT_nominal);
  EXPECT_EQ(r.outcome, Outcome::Failure);
  EXPECT_EQ(r.reason_class(), reason::kDropped) << r.reason;
}

// A peg lying in a finger's half-cylinder groove of its own radius (a zero-clearance imprint),
// pressed in by 50 N (its weight: 1 kg under 50 m/s² along the closing axis). At rest the
// contact forces on it add up to the pressing force within 1 %, with no lateral push beyond
// 1 % of it: the imprint's surface gives no spurious force.
TEST_P(ContactPhysics, ImprintAtRestReturnsThePressingForce) {
  test::TempDir dir;
  const TriMesh finger = scad_solid(dir, "imprint",
                                    "difference() { translate([-15,-15,-20]) cube([15,30,40]);"
                                    " rotate([0,0,0]) translate([0,0,-25]) cylinder(r=8, h=50, $fn=180); }");
  ModelDesc d;
  d.time_step_s = 0.001;
  d.gravity_W = Vec3(-50, 0, 0);  // presses the peg along −x into the groove
  d.material = {0.4, 0.4, 0.4, 0};
  BodyDesc f;
  f.name = "finger";
  f.role = BodyRole::FingerLeft;
  f.dynamic = false;
  d.bodies.push_back(f);
  const TriMesh peg = make_cylinder_mesh(0.008, 0.03, 180);
  const MassProperties mp = mass_properties(peg, 1.0);
  BodyDesc o;
  o.name = "object";
  o.role = BodyRole::Object;
  o.mass_kg = 1.0;
  o.p_BBcm = mp.p_com;
  o.I_Bcm = mp.I_com;
  o.X_WB = Pose::Identity();  // the cylinder along z, its axis on the groove's
  d.bodies.push_back(o);
  d.contact_model = contact_model_for(d, {cached_solid_field(finger, FieldSettings{}), cached_solid_field(peg, FieldSettings{})});
  auto w = engine_->build(d);
  const bool compliant = engine_has("compliant-contact");
  const int steps = compliant ? 300 : 500;
  Vec3 sum = Vec3::Zero();
  int n = 0;
  for (int i = 0; i < steps; ++i) {
    w->step();
    if (i < steps - 100) continue;
    for (const Contact& c : w->contacts()) {
      if (c.body_a == 1) sum += c.f_a_W;
      else if (c.body_b == 1) sum -= c.f_a_W;
    }
    ++n;
  }
  const Vec3 f_mean = sum / n;
  EXPECT_NEAR(f_mean.x(), 50.0, 0.5) << f_mean.transpose();
  EXPECT_LE(Vec3(0, f_mean.y(), f_mean.z()).norm(), 0.5) << f_mean.transpose();
  EXPECT_LT(w->body_state(1).v_WB.norm(), 1e-3);
}

INSTANTIATE_TEST_SUITE_P(AllEngines, ContactPhysics, ::testing::ValuesIn(test::engine_names()), test::engine_param_name);
