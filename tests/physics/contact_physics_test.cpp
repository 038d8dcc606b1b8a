// Contact geometry against mechanics, on every engine: what finger shapes exist for. A V-groove
// centres a peg iff its flanks are steeper than the friction angle; a thin wall is held by flat
// fingers at small tilts iff 2μF > mg; an object pressed into its own imprint feels exactly
// the pressing force back. Written from the mechanics, not from the implementation.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <numbers>

#include "fingerforge/finger_design.hpp"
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
  vv.left = vv.right = test::scad_solid(dir, "vfinger", vfinger);
  vv.description = "v-groove 30°";
  return vv;
}
// How far the peg, started 3 mm off across the groove, ends from its bottom (mm).
double peg_offset_after_grasp_mm(const GraspSimulator& sim, const Scenario& s) {
  const GraspRecord r = sim.run(s.X_OT_nominal * offset_pose(Vec3(0, 0.003, 0), Vec3::Zero()));
  EXPECT_TRUE(r.held()) << r.reason;
  return std::abs(r.X_TO_final.translation().y()) * 1e3;
}
// The same for the peg wedged in the groove vv (μ 0.8 > tan 30°: its steps solved again for
// Coulomb's law), with these engine settings.
double wedged_peg_offset_mm(const Engine& engine, const FingerPair& vv, const std::map<std::string, std::string>& settings) {
  Scenario peg = load_scenario(test::scenario("peg"));
  peg.material.mu_finger_object = 0.8;
  return peg_offset_after_grasp_mm(test::simulator_for(engine, peg, vv, settings), peg);
}
}  // namespace

namespace {
void check_v_groove(const Engine& engine, const std::map<std::string, std::string>& settings) {
  test::TempDir dir;
  const FingerPair vv = v_groove_fingers(dir);
  for (double mu : {0.4, 0.8}) {
    SCOPED_TRACE(mu);
    Scenario s = load_scenario(test::scenario("peg"));
    s.material.mu_finger_object = mu;
    const double y_mm = peg_offset_after_grasp_mm(test::simulator_for(engine, s, vv, settings), s);
    if (std::tan(kGrooveTheta) > mu) {
      EXPECT_LE(y_mm, 0.3) << "the peg should slide to the groove's bottom";
    } else {
      EXPECT_NEAR(y_mm, 3.0, 0.3) << "the peg is wedged: friction holds it where it first touched";
    }
  }
}
}  // namespace

TEST_P(ContactPhysics, VGrooveCentresThePegIffTheFlankIsSteeperThanFriction) { check_v_groove(*engine_, {}); }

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
    return peg_offset_after_grasp_mm(test::simulator_for(*engine, s, vv, settings), s);
  };
  const double resolved = offset_mm({}), once = offset_mm({{"coulomb_solves", "1"}});
  EXPECT_NEAR(resolved, 3.0, 0.3) << "re-solved until Coulomb's law holds: wedged where it first touched";
  EXPECT_LT(once, 2.5) << "one solve per step: the pyramid's bound lets the wedged peg slide";
}

// ODE's friction guess (`guess_friction`, on by default: docs/engines.md) only changes how the
// first solve of a step is found, not what it is: where its checks pass, the solution is the
// bounded problem's own (that problem's solution is unique). So a grasp with the guess and one
// without end in the same pose to rounding — the cube's box pinch (flat faces: held points well
// inside their friction, and slipping ones at their bound, both guessed) within 1e-12 m, where
// its two solves' rounding left 1e-15 m (accepting a free axis's friction unchecked: 1.3e-10 m);
// the peg wedged in a V-groove (steps solved again for Coulomb's law) within 1e-12 m, where
// rounding left 2e-15 m (unchecked: 5e-11 m).
TEST(OdeFrictionGuess, TheGraspEndsWhereItEndsWithoutTheGuessToRounding) {
  const auto engine = Registry::global().create<Engine>("ode");
  const Scenario s = load_scenario(test::scenario("cube"));
  auto final_pose = [&](const char* guess) {
    const GraspRecord r = test::simulator_for(*engine, s, base_fingers(s), {{"guess_friction", guess}}).run(s.X_OT_nominal);
    EXPECT_EQ(r.outcome, Outcome::Success) << r.reason;
    return r.X_TO_final;
  };
  const Pose guessed = final_pose("1"), bounded = final_pose("0");
  EXPECT_LT((guessed.translation() - bounded.translation()).norm(), 1e-12);
  EXPECT_LT((guessed.linear() - bounded.linear()).norm(), 1e-10);
  // the wedged peg (μ 0.8 in the 30° V-groove): steps solved again for Coulomb's law
  test::TempDir dir;
  const FingerPair vv = v_groove_fingers(dir);
  const double wedged_guessed = wedged_peg_offset_mm(*engine, vv, {{"guess_friction", "1"}}),
               wedged_bounded = wedged_peg_offset_mm(*engine, vv, {{"guess_friction", "0"}});
  EXPECT_LT(std::abs(wedged_guessed - wedged_bounded), 1e-9) << "mm";
}

// ODE's pressed guess (`guess_pressed`, on by default: docs/engines.md): a point pressed last
// step whose friction axes are both guessed takes its normal and free friction rows without
// bounds (distance joints, factored in one go), checked after the solve (a normal force that
// pulls makes it a contact joint again). Where the check passes, the solution is the bounded
// problem's own, so the grasp ends where it ends with every normal row bounded, to rounding:
// the cube's box pinch (held on flat faces, resting on the plate; with the default surface layer
// and with none, where every pressed row corrects a depth) and the peg wedged in the V-groove
// (its steps solved again for Coulomb's law). Measured 2026-12-23: 8e-17 m, 2e-16 m and 1.5e-14 m
// apart; with the pressed rows' depth correction halved on purpose the layerless cube ends
// 1.9e-11 m apart and this test fails.
TEST(OdePressedGuess, TheGraspEndsWhereItEndsWithBoundedNormalsToRounding) {
  const auto engine = Registry::global().create<Engine>("ode");
  const Scenario s = load_scenario(test::scenario("cube"));
  auto final_pose = [&](const char* pressed, const char* layer_mm) {
    const GraspRecord r =
        test::simulator_for(*engine, s, base_fingers(s), {{"guess_pressed", pressed}, {"surface_layer_mm", layer_mm}}).run(s.X_OT_nominal);
    EXPECT_EQ(r.outcome, Outcome::Success) << r.reason;
    return r.X_TO_final;
  };
  // with the default surface layer the pressed points rest within it; without one, every pressed
  // point is below the surface and its normal row corrects the depth (ERP), as a contact joint's
  for (const char* layer_mm : {"0.05", "0"}) {
    const Pose pressed = final_pose("1", layer_mm), bounded = final_pose("0", layer_mm);
    EXPECT_LT((pressed.translation() - bounded.translation()).norm(), 1e-12) << "surface layer " << layer_mm << " mm";
    EXPECT_LT((pressed.linear() - bounded.linear()).norm(), 1e-10) << "surface layer " << layer_mm << " mm";
  }
  test::TempDir dir;
  const FingerPair vv = v_groove_fingers(dir);
  const double wedged_pressed = wedged_peg_offset_mm(*engine, vv, {{"guess_pressed", "1"}}),
               wedged_bounded = wedged_peg_offset_mm(*engine, vv, {{"guess_pressed", "0"}});
  EXPECT_LT(std::abs(wedged_pressed - wedged_bounded), 1e-9) << "mm";
}

// A 2 mm wall, 50 g, standing on the plate, pinched on its faces by flat block fingers whose
// faces are tilted against it by 0°, 4° and 8° about the approach axis and about the jaw axis.
// At F = 2 N and μ = 0.4 the friction capacity 2μF = 1.6 N is over three times the weight
// 0.49 N: held, slipping at most 1 mm, at every tilt. At μ = 0.05 (2μF = 0.2 N < mg) it drops.
namespace {
Scenario thin_wall_scenario(const test::TempDir& dir) {
  Scenario s = load_scenario(test::scenario("peg"));
  const TriMesh wall = test::scad_solid(dir, "wall", "translate([-1,-20,0]) cube([2,40,40]);");
  write_stl(dir / "wall.stl", wall);
  s.object.mesh = dir / "wall.stl";
  s.object.mass_kg = 0.05;
  s.gripper.force_N = 2.0;
  s.material.mu_finger_object = 0.4;
  return s;
}
void check_thin_wall(const Engine& engine, const std::map<std::string, std::string>& settings, bool slow) {
  test::TempDir dir;
  Scenario s = thin_wall_scenario(dir);
  FingerPair flat = base_fingers(s);
  auto simulator = [&] { return test::simulator_for(engine, s, flat, settings); };
  std::vector<Vec3> tilts{Vec3::Zero(), Vec3(0, 0, 4 * kDeg), Vec3(0, 0, 8 * kDeg), Vec3(0, 4 * kDeg, 0), Vec3(0, 8 * kDeg, 0)};
  if (slow) tilts = {Vec3::Zero(), Vec3(0, 0, 8 * kDeg), Vec3(0, 8 * kDeg, 0)};  // seconds per grasp: the extremes
  {
    const GraspSimulator sim = simulator();
    for (const Vec3& w : tilts) {
      SCOPED_TRACE(w.transpose() / kDeg);
      const GraspRecord r = sim.run(s.X_OT_nominal * offset_pose(Vec3::Zero(), w));
      ASSERT_TRUE(r.held()) << r.reason;
      EXPECT_LE(r.slip_m, 0.001);
    }
  }
  s.material.mu_finger_object = 0.05;
  const GraspRecord r = simulator().run(s.X_OT_nominal);
  EXPECT_EQ(r.outcome, Outcome::Failure);
  EXPECT_EQ(r.reason_class(), reason::kDropped) << r.reason;
}
}  // namespace

TEST_P(ContactPhysics, ThinWallIsHeldAtSmallTiltsIffFrictionExceedsWeight) {
  check_thin_wall(*engine_, {}, engine_has("compliant-contact"));
}

// ODE's guesses (`guess_friction`, `guess_pressed`, `guess_passes`, on by default:
// docs/engines.md) change how a solve is found: a solve whose guesses all held meets every
// condition of its bounded problem, whose solution is unique. With `check_guesses` the engine
// takes every such solve again from the same state with every row bounded and records a
// `failure: simulation` where the two end more than 1e-8 m/s apart. Checked on grasps that take
// Coulomb's further passes, guessed: the thin wall pinched by fingers tilted 0°, 4° and 8° about
// the approach and the jaw axis, the peg in the 30° V-groove (wedged at μ 0.8, sliding down the
// flanks at μ 0.4), the cube pinched too weakly to hold it. Measured 2026-12-24: at most 1.05e-9
// m/s; with a fixed axis's slip taken at the poses the step left instead of the rows' lever arms,
// the tilted wall's solves were up to 3.7 cm/s apart (docs/engines.md, ODE section).
TEST(OdeGuessCheck, EverySolveAGuessFoundIsItsBoundedProblemsSolution) {
  const auto engine = Registry::global().create<Engine>("ode");
  const std::map<std::string, std::string> checked{{"check_guesses", "1"}};
  auto expect_checked = [](const GraspRecord& r) { EXPECT_NE(r.reason_class(), reason::kSimulation) << r.reason; };
  test::TempDir dir;
  const Scenario wall = thin_wall_scenario(dir);
  const GraspSimulator wall_sim = test::simulator_for(*engine, wall, base_fingers(wall), checked);
  for (const Vec3& w : {Vec3(Vec3::Zero()), Vec3(0, 0, 4 * kDeg), Vec3(0, 0, 8 * kDeg), Vec3(0, 4 * kDeg, 0), Vec3(0, 8 * kDeg, 0)}) {
    SCOPED_TRACE(w.transpose() / kDeg);
    expect_checked(wall_sim.run(wall.X_OT_nominal * offset_pose(Vec3::Zero(), w)));
  }
  const FingerPair vv = v_groove_fingers(dir);
  for (double mu : {0.8, 0.4}) {
    SCOPED_TRACE(mu);
    Scenario s = load_scenario(test::scenario("peg"));
    s.material.mu_finger_object = mu;
    expect_checked(test::simulator_for(*engine, s, vv, checked).run(s.X_OT_nominal));
  }
  Scenario weak = load_scenario(test::scenario("cube"));
  weak.gripper.force_N = 0.25;
  expect_checked(test::simulator_for(*engine, weak, base_fingers(weak), checked).run(weak.X_OT_nominal));
}

// A peg lying in a finger's half-cylinder groove of its own radius (a zero-clearance imprint),
// pressed in by 50 N (its weight: 1 kg under 50 m/s² along the closing axis). At rest the
// contact forces on it add up to the pressing force within 1 %, with no lateral push beyond
// 1 % of it: the imprint's surface gives no spurious force.
TEST_P(ContactPhysics, ImprintAtRestReturnsThePressingForce) {
  test::TempDir dir;
  const TriMesh finger = test::scad_solid(dir, "imprint",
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

// Torsional friction. A flywheel (0.2 kg, 1e-4 kg·m² about its axis; no gravity) is pinched on
// its flat faces by two tube-tipped fingers (a ring contact, R 9.5–10 mm: every point of it
// R̄ = 9.75 mm from the axis) with F = 2 N each, then the gripper turns about the jaw axis. By
// Coulomb's law each ring passes at most μ F R̄ of torque (μ 0.4: 7.8 mN·m), so
//  - turned at a constant 20 rad/s the flywheel slips in the fingers and spins up at
//    α = 2 μ F R̄ / I = 156 rad/s², to 7.8 rad/s after 50 ms;
//  - turned with an angular acceleration of α/2 it sticks: it turns with the fingers;
//  - turned at a constant 10 rad/s, it catches up with the fingers after 10/α = 64 ms and then
//    turns with them, no faster: friction stops a slip, it never drives one. (Slipping for
//    long, the wheel drifts across the fingers: an off-centre ring's friction on a spinning
//    face has a resultant across its offset, so the centred pinch is only neutrally stable, and
//    the solvers' uneven split of the normal force over the ring seeds the offset. Bullet's
//    wheel was 5 mm off after 160 ms at 20 rad/s, its ring running off the face, hence the
//    short slips here.)
// (A friction bounded per tangent direction, a pyramid, would spin it up at 4/π of α: both
// components of each point's friction at their bound as it slips along the ring.)
namespace {
struct FlywheelPinch {
  static constexpr double kMu = 0.4, kForce_N = 2, kI_kg_m2 = 1e-4, kR_m = 0.00975;
  static constexpr double kAlpha = 2 * kMu * kForce_N * kR_m / kI_kg_m2;  // rad/s², slipping
  ModelDesc d;
  std::vector<Pose> X_WB;
  explicit FlywheelPinch(const test::TempDir& dir) {
    const TriMesh wheel = test::scad_solid(dir, "wheel", "rotate([0,90,0]) cylinder(r=15, h=10, center=true, $fn=120);");
    const TriMesh tube = test::scad_solid(dir, "tube",
                                    "rotate([0,90,0]) difference() { cylinder(r=10, h=20, center=true, $fn=120);"
                                    " cylinder(r=9.5, h=22, center=true, $fn=120); }");
    d.time_step_s = 0.001;
    d.gravity_W = Vec3::Zero();
    d.material = {kMu, kMu, kMu, 0};
    // the wheel's centre on the jaw axis (world x), the base 70 mm above, the tubes' ends 1 mm
    // off the wheel's faces
    X_WB = {Pose::Identity(), make_pose(Vec3(0, 0, 0.07), Vec3::Zero()), make_pose(Vec3(-0.016, 0, 0), Vec3::Zero()),
            make_pose(Vec3(0.016, 0, 0), Vec3::Zero())};
    BodyDesc o;
    o.name = "flywheel";
    o.role = BodyRole::Object;
    o.mass_kg = 0.2;
    o.I_Bcm = Vec3(kI_kg_m2, 0.6 * kI_kg_m2, 0.6 * kI_kg_m2).asDiagonal();
    o.X_WB = X_WB[0];
    d.bodies.push_back(o);
    test::add_test_gripper(d, X_WB, 1);
    const auto finger = cached_solid_field(tube, FieldSettings{});
    d.contact_model = contact_model_for(d, {cached_solid_field(wheel, FieldSettings{}), nullptr, finger, finger});
  }
  // The flywheel's spin about the jaw axis (rad/s) after each step of the gripper turning at
  // omega_at(step) (rad/s, from the first step after the fingers have closed).
  std::vector<double> spins(const Engine& e, const std::function<double(int)>& omega_at, int steps,
                            const std::map<std::string, std::string>& settings) const {
    ModelDesc with = d;
    with.settings = settings;
    auto w = e.build(with);
    w->set_finger_motor(0.05, kForce_N);
    for (int i = 0; i < 100; ++i) w->step();  // closed and pressing
    std::vector<double> spin;
    for (int i = 0; i < steps; ++i) {
      const Vec3 w_W = omega_at(i) * Vec3::UnitX(), p_base = w->body_state(1).X_WB.translation();
      w->set_base_velocity(w_W.cross(p_base), w_W);  // about the jaw axis, the world's x
      w->step();
      spin.push_back(w->body_state(0).w_WB.x());
    }
    return spin;
  }
  // The flywheel's spin after 50 ms of the gripper turning at ω(t) = w0 + a·t, and the gripper's.
  std::pair<double, double> spin_after_turning(const Engine& e, double w0, double a,
                                              const std::map<std::string, std::string>& settings = {}) const {
    const double h = d.time_step_s;
    const auto spin = spins(e, [&](int i) { return w0 + a * (i + 1) * h; }, 50, settings);
    return {spin.back(), w0 + a * 50 * h};
  }
};

// Slipping within 10 %: the solvers' own tolerance on Coulomb's law (ODE re-solves a step while
// a contact's friction is more than 10 % off μN), the ring's width (9.5–10 mm) within 3 %.
void check_flywheel(const Engine& engine, const std::map<std::string, std::string>& settings) {
  test::TempDir dir;
  const FlywheelPinch fp(dir);
  const auto [slipping, w_fingers] = fp.spin_after_turning(engine, 20, 0, settings);
  EXPECT_NEAR(slipping, fp.kAlpha * 0.05, 0.1 * fp.kAlpha * 0.05) << "fingers at " << w_fingers << " rad/s";
  const auto [sticking, w_turned] = fp.spin_after_turning(engine, 0, fp.kAlpha / 2, settings);
  EXPECT_NEAR(sticking, w_turned, 0.05 * w_turned) << "below the ring's torque limit the flywheel turns with the fingers";
  // turned at 10 rad/s: the flywheel catches up with the fingers after 10/α = 64 ms and from
  // then on turns with them, no faster
  const auto up = fp.spins(engine, [](int) { return 10.0; }, 150, settings);
  EXPECT_NEAR(up[31], fp.kAlpha * 0.032, 0.1 * fp.kAlpha * 0.032) << "32 ms: half way, spinning up at α";
  double off = 0;
  for (std::size_t i = 80; i < up.size(); ++i) off = std::max(off, std::abs(up[i] - 10.0));
  EXPECT_LT(off, 0.05 * 10.0) << "from 80 to 150 ms the flywheel turns with the fingers (most off, rad/s)";
}
}  // namespace

TEST_P(ContactPhysics, TorsionalFrictionOfARingContactSpinsAFlywheelAtTwoMuFROverI) { check_flywheel(*engine_, {}); }

// ODE's friction per patch (`friction_patch_deg`, a speed setting, off by default: docs/engines.md)
// carries a patch's friction as one joint and a torsion motor, a soft finger's limit surface in
// place of the points' own friction. The mechanics above must hold with it too: the flywheel's
// torsion, the V-groove's wedge, the thin wall's hold and drop.
TEST(OdeFrictionPatches, TheAnalyticContactCasesHoldWithFrictionPerPatch) {
  const auto engine = Registry::global().create<Engine>("ode");
  const std::map<std::string, std::string> patches{{"friction_patch_deg", "15"}};
  {
    SCOPED_TRACE("flywheel");
    check_flywheel(*engine, patches);
  }
  {
    SCOPED_TRACE("V-groove");
    check_v_groove(*engine, patches);
  }
  {
    SCOPED_TRACE("thin wall");
    check_thin_wall(*engine, patches, false);
  }
}

// A part held with friction to spare stays where the fingers hold it: while the hand holds
// still, it neither slips in the fingers nor do the fingers sink into it — a contact's
// penetration follows from its stiffness once, it does not grow. Over the 0.5 s hold the part
// moves less than 1 µm and 0.001° relative to the left finger, and the gap between the fingers
// changes by less than 1 µm. (Relative to the fingers, not the hand: Bullet's slider joints give
// back a few micrometres of the lift's sag during the hold, carrying the fingers and the part
// with them; that is the joints', not the contacts'.)
namespace {
void expect_still_in_the_hold(const GraspSimulator& sim, const Pose& X_OT) {
  std::vector<std::vector<Pose>> hold;
  const GraspRecord r = sim.run(X_OT, [&](const TrajectoryFrame& f) {
    if (f.phase == "hold") hold.push_back(f.X_WB);
  });
  ASSERT_TRUE(r.held()) << r.reason;
  ASSERT_GE(hold.size(), 40u);  // frames every 10 steps over 0.5 s
  // body ids: fixture 0, object 1, gripper base 2, fingers 3 and 4 (grasp.cpp)
  auto relative = [](const std::vector<Pose>& X, int from, int id) { return Pose(X[from].inverse() * X[id]); };
  const Pose X_FO0 = relative(hold.front(), 3, 1), X_FO1 = relative(hold.back(), 3, 1);
  EXPECT_LT((X_FO1.translation() - X_FO0.translation()).norm() * 1e6, 1.0) << "µm";
  EXPECT_LT(Eigen::AngleAxisd(Mat3(X_FO0.linear().transpose() * X_FO1.linear())).angle() / kDeg, 0.001) << "°";
  const double gap0_m = relative(hold.front(), 3, 4).translation().norm(), gap1_m = relative(hold.back(), 3, 4).translation().norm();
  EXPECT_LT(std::abs(gap1_m - gap0_m) * 1e6, 1.0) << "µm";
}
}  // namespace

// The cube (30 mm, 50 g) pinched at 50 N between flat blocks with μ 0.4: a friction capacity of
// 40 N against its 0.49 N weight.
TEST_P(ContactPhysics, AHeldPartDoesNotCreepInTheFingers) {
  const Scenario s = load_scenario(test::scenario("cube"));
  ASSERT_DOUBLE_EQ(s.gripper.force_N, 50.0);
  expect_still_in_the_hold(test::simulator_for(*engine_, s, base_fingers(s), {}), s.X_OT_nominal);
}

// The same for the grasp fingerforge designs: the bracket (50 g) in its own imprint fingers (IFM
// at the start values) pinched at 50 N at the nominal pose, 16 conformal points. On ODE:
// measured 2026-12-24 with its contact CFM at 1e-6, the default until then, the bracket turned
// 0.038° and moved 8.4 µm in the fingers over the hold, the gap closing by 1.6 µm (through lift
// and hold it turned at 0.12°/s, so it never slept), and this test failed; at 3e-8 it is still.
// (Bullet's sequential-impulse solver lets the same grasp creep 5.8 µm and 0.016° over the hold
// at its defaults — docs/engines.md, Bullet — which is not fixed; this test is ODE's.)
TEST(OdeHeldPart, TheBracketInItsImprintDoesNotCreepInTheFingers) {
  const auto engine = Registry::global().create<Engine>("ode");
  const Scenario s = load_scenario(test::scenario("bracket"));
  ASSERT_DOUBLE_EQ(s.gripper.force_N, 50.0);
  const FingerMethod ifm = load_finger_method(Registry::global(), s, "ifm");
  const GeneratedFingers g = generate_fingers(ifm, s, load_solid(s.object.mesh, "object"), {});
  expect_still_in_the_hold(test::simulator_for(*engine, s, g.pair, {}), s.X_OT_nominal);
}
