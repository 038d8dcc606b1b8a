// Analytic physics cases, run for every engine plugin the registry finds. Each test checks
// the engine against mechanics, not against its own earlier output.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "fingerforge/sdk/engine.hpp"
#include "fingerforge/field_contacts.hpp"
#include "fingerforge/sdk/number_text.hpp"
#include "fingerforge/registry.hpp"
#include "engine_test.hpp"

using namespace ff;

namespace {

constexpr double g = 9.81;

class EnginePhysics : public test::EngineTest {};

std::shared_ptr<const SolidField> box_field(const Vec3& half, const Pose& X = Pose::Identity(), FieldSettings f = {}) {
  return cached_solid_field(make_box_mesh(half, X), f);
}

BodyDesc fixture_body(const Pose& X_WB = Pose::Identity()) {
  BodyDesc b;
  b.name = "fixture";
  b.role = BodyRole::Fixture;
  b.dynamic = false;
  b.X_WB = X_WB;
  return b;
}

BodyDesc cube_body(double side, double mass, const Pose& X_WB) {
  BodyDesc b;
  b.name = "object";
  b.role = BodyRole::Object;
  b.mass_kg = mass;
  b.I_Bcm = Mat3::Identity() * mass * side * side / 6;
  b.X_WB = X_WB;
  return b;
}

// A long slab whose top face passes through the world origin, tilted by theta about y, and a
// 30 mm, 50 g cube resting on it.
ModelDesc incline(double theta, double mu) {
  ModelDesc d;
  d.time_step_s = 0.001;
  d.material = {mu, mu, mu, 0};
  const Mat3 R = Eigen::AngleAxisd(theta, Vec3::UnitY()).toRotationMatrix();
  Pose X_WS = Pose::Identity();
  X_WS.linear() = R;
  d.bodies.push_back(fixture_body(X_WS));
  Pose X = Pose::Identity();
  X.linear() = R;
  X.translation() = R * Vec3(0.05, 0, 0.015);
  d.bodies.push_back(cube_body(0.03, 0.05, X));
  // a plane's distance field is linear: a 1 mm voxel reproduces it exactly and keeps the
  // 0.6 m slab small
  FieldSettings coarse;
  coarse.voxel_m = 0.001;
  coarse.sample_spacing_m = 0.002;
  d.contact_model = contact_model_for(d, {box_field(Vec3(0.3, 0.03, 0.005), make_pose(Vec3(0.25, 0, -0.005), Vec3::Zero()), coarse),
                                          box_field(Vec3::Constant(0.015))});
  return d;
}

// Displacements of the cube along the slope (downhill positive) at each of `times_s`, on the
// incline world d (tilted by theta).
std::vector<double> slide_at(const Engine& e, const ModelDesc& d, double theta, std::vector<double> times_s) {
  auto w = e.build(d);
  const Vec3 p0 = w->body_state(1).X_WB.translation();
  const Vec3 downhill = Eigen::AngleAxisd(theta, Vec3::UnitY()).toRotationMatrix() * Vec3(1, 0, 0);
  std::vector<double> out;
  long steps = 0;
  for (double t : times_s) {
    for (; steps < std::lround(t / 0.001); ++steps) w->step();
    out.push_back((w->body_state(1).X_WB.translation() - p0).dot(downhill));
  }
  return out;
}
std::vector<double> slide_at(const Engine& e, double theta, double mu, std::vector<double> times_s,
                             std::map<std::string, std::string> settings = {}) {
  ModelDesc d = incline(theta, mu);
  d.settings = std::move(settings);
  return slide_at(e, d, theta, std::move(times_s));
}
double slide(const Engine& e, double theta, double mu, double seconds) { return slide_at(e, theta, mu, {seconds})[0]; }

// A 30 mm cube of 50 g on a slab between two 10 × 20 × 40 mm box fingers on a kinematic base,
// the base 70 mm above the TCP. Body poses, by id (fixture, cube, base, left, right): the
// gripper's TCP at X_WT with its fingers open, 2 mm from the cube's faces when centred.
std::vector<Pose> pinch_poses(const Pose& X_WT, const Pose& X_WO) {
  const Pose X_TG = make_pose(Vec3(0, 0, 0.07), Vec3::Zero());
  const Pose X_GL = make_pose(Vec3(-0.022, 0, -0.05), Vec3::Zero()), X_GR = make_pose(Vec3(0.022, 0, -0.05), Vec3::Zero());
  return {Pose::Identity(), X_WO, X_WT * X_TG, X_WT * X_TG * X_GL, X_WT * X_TG * X_GR};
}
ModelDesc cube_pinch(const std::vector<Pose>& X_WB) {
  ModelDesc d;
  d.time_step_s = 0.001;
  d.bodies.push_back(fixture_body());
  d.bodies.push_back(cube_body(0.03, 0.05, X_WB[1]));
  d.bodies[0].X_WB = X_WB[0];
  test::add_test_gripper(d, X_WB, 2);
  const auto finger = box_field(Vec3(0.005, 0.01, 0.02));
  d.contact_model = contact_model_for(d, {box_field(Vec3(0.05, 0.05, 0.005), make_pose(Vec3(0, 0, -0.005), Vec3::Zero())),
                                          box_field(Vec3::Constant(0.015)), nullptr, finger, finger});
  return d;
}

}  // namespace

TEST_P(EnginePhysics, BoxRestsOnFixture) {
  auto w = engine_->build(incline(0, 0.4));
  const Vec3 p0 = w->body_state(1).X_WB.translation();
  double max_depth = 0;
  for (int i = 0; i < 1000; ++i) {
    w->step();
    for (const Contact& c : w->contacts()) max_depth = std::max(max_depth, c.depth_m);
  }
  const Vec3 p1 = w->body_state(1).X_WB.translation();
  EXPECT_LT(max_depth, 0.0005);
  EXPECT_LT((p1 - p0).norm(), 0.001);
  EXPECT_LT(w->body_state(1).v_WB.norm(), 1e-3);
}

TEST_P(EnginePhysics, InclineHoldsBelowFrictionAngle) {
  const double mu = 0.4, theta_star = std::atan(mu);
  const double theta = theta_star - 3 * std::numbers::pi / 180;
  if (engine_has("stiction")) {
    EXPECT_LT(std::abs(slide(*engine_, theta, mu, 1.0)), 0.001);
    return;
  }
  // Regularized friction (capability "regularized-friction"): below the transition velocity
  // vt the friction force is μ·N·v/vt, so the block creeps at the speed where that balances
  // the slope, v = vt·tanθ/μ. Stated for two transition velocities: the creep must follow vt.
  ASSERT_TRUE(engine_has("regularized-friction")) << "an engine without stiction must declare regularized friction";
  for (double vt_mm_s : {10.0, 5.0}) {
    SCOPED_TRACE(vt_mm_s);
    const auto s = slide_at(*engine_, theta, mu, {0.5, 1.0}, {{"transition_velocity_mm_s", std::to_string(vt_mm_s)}});
    const double v_expected = vt_mm_s * 1e-3 * std::tan(theta) / mu;
    const double v_measured = (s[1] - s[0]) / 0.5;  // after the first half second's transient
    EXPECT_NEAR(v_measured, v_expected, 0.3 * v_expected) << "crept " << s[1] * 1e3 << " mm in 1 s";
    EXPECT_LT(s[1], 2 * v_expected * 1.0);
  }
}

TEST_P(EnginePhysics, InclineSlidesAboveFrictionAngleWithCoulombAcceleration) {
  const double mu = 0.4, theta_star = std::atan(mu);
  const double theta = theta_star + 3 * std::numbers::pi / 180;
  const double t = 1.0;
  const double s = slide(*engine_, theta, mu, t);
  const double a_expected = g * (std::sin(theta) - mu * std::cos(theta));
  const double a_measured = 2 * s / (t * t);
  EXPECT_NEAR(a_measured, a_expected, 0.15 * a_expected) << "slid " << s * 1e3 << " mm";
}

TEST_P(EnginePhysics, InclineUsesTheObjectFixtureCoefficientOfItsPair) {
  // Three different pair coefficients; only object–fixture acts on the block. (Simbody combines
  // per-surface values, so this checks the engine's per-role solve as much as the table.)
  const double mu = 0.4, theta = std::atan(mu) + 3 * std::numbers::pi / 180, t = 1.0;
  ModelDesc d = incline(theta, mu);
  d.material = {0.8, mu, 0.6, 0};
  const double s = slide_at(*engine_, d, theta, {t})[0];
  const double a_expected = g * (std::sin(theta) - mu * std::cos(theta));
  EXPECT_NEAR(2 * s / (t * t), a_expected, 0.15 * a_expected) << "slid " << s * 1e3 << " mm";
}

// A cube let go while it slides on a level slab has only its friction μmg against it: it stops
// after v²/(2μg), in v/(μg), and then stays where it stopped — friction brings a part to rest,
// it never pushes it back. The cube is pushed by the gripper's left finger (the base moving at
// 0.1 m/s, the finger at its open stop, its face flat on the cube's whole side so that the push
// cannot tip it) and let go when the base stops; the right finger is 31 mm away.
TEST_P(EnginePhysics, ACubeLetGoWhileSlidingStopsAfterVSquaredOverTwoMuGAndStaysThere) {
  const double mu = 0.4, v_push = 0.1;
  // the fingers 0.5 mm above the slab, the left finger's face 1 mm from the cube's
  const Pose X_WT = make_pose(Vec3(0, 0, 0.0005), Vec3::Zero());
  std::vector<Pose> X = pinch_poses(X_WT, make_pose(Vec3(-0.001, 0, 0.015), Vec3::Zero()));
  X[4] = X[2] * make_pose(Vec3(0.05, 0, -0.05), Vec3::Zero());
  ModelDesc d = cube_pinch(X);
  d.material = {mu, mu, mu, 0};
  const std::unique_ptr<World> w = engine_->compile(d)->make_world();
  w->reset(X);
  w->set_finger_motor(0, 50);
  w->set_base_velocity(Vec3(v_push, 0, 0), Vec3::Zero());
  for (int i = 0; i < 60; ++i) w->step();  // touches after 10 ms, then 50 ms of pushing
  w->set_base_velocity(Vec3::Zero(), Vec3::Zero());
  auto touches_finger = [&] {
    for (const Contact& c : w->contacts())
      if ((c.body_a == 1 && c.body_b == d.finger_left) || (c.body_a == d.finger_left && c.body_b == 1)) return true;
    return false;
  };
  // let go: the first step after which the finger no longer touches the cube
  int t_release = 0;
  do {
    w->step();
    ++t_release;
  } while (touches_finger() && t_release < 100);
  ASSERT_LT(t_release, 100) << "the finger did not let the cube go";
  const BodyState released = w->body_state(1);
  const double v0 = released.v_WB.x();
  ASSERT_GT(v0, 0.5 * v_push) << "the push did not set the cube sliding";
  // slide until it stops (its speed under 1 mm/s), at most 0.2 s
  int steps = 0;
  while (w->body_state(1).v_WB.norm() > 1e-3 && steps < 200) {
    w->step();
    ++steps;
  }
  const double t_stop = 0.001 * steps;
  const double slid = w->body_state(1).X_WB.translation().x() - released.X_WB.translation().x();
  EXPECT_NEAR(t_stop, v0 / (mu * g), 0.1 * v0 / (mu * g)) << "from " << v0 << " m/s";
  EXPECT_NEAR(slid, v0 * v0 / (2 * mu * g), 0.1 * v0 * v0 / (2 * mu * g)) << "from " << v0 << " m/s";
  // and then at rest for half a second: not pushed back, not creeping on
  const Vec3 p_stop = w->body_state(1).X_WB.translation();
  double fastest = 0;
  for (int i = 0; i < 500; ++i) {
    w->step();
    fastest = std::max(fastest, w->body_state(1).v_WB.norm());
  }
  EXPECT_LT((w->body_state(1).X_WB.translation() - p_stop).norm(), 5e-5) << "moved after it had stopped";
  EXPECT_LT(fastest, 2e-3) << "moved after it had stopped";
}

// ODE's sleep (`sleep_steps`, on by default; docs/engines.md): a part still on its fixture
// while the gripper moves towards it stops being solved — it stays exactly where it is, its
// contacts still carrying its weight — and wakes in the step the finger reaches it, which then
// pushes it along at the finger's speed, as a part never put to sleep is pushed.
TEST(OdeSleep, APartAtRestSleepsUntilAFingerPushesIt) {
  const auto engine = Registry::global().create<Engine>("ode");
  const double v_push = 0.05, m = 0.05;
  // the fingers 0.5 mm above the slab, the left finger's face 9 mm from the cube's (it
  // arrives after 180 ms), the right one out of the way
  std::vector<Pose> X = pinch_poses(make_pose(Vec3(-0.008, 0, 0.0005), Vec3::Zero()), make_pose(Vec3(0, 0, 0.015), Vec3::Zero()));
  X[4] = X[2] * make_pose(Vec3(0.05, 0, -0.05), Vec3::Zero());
  struct Seen {
    Pose X_rest, X_still, X_pushed;
    double weight_N = 0, v_pushed = 0;
  };
  auto run = [&](const std::string& sleep_steps) {
    ModelDesc d = cube_pinch(X);
    d.settings = {{"sleep_steps", sleep_steps}};
    const std::unique_ptr<World> w = engine->compile(d)->make_world();
    w->reset(X);
    w->set_finger_motor(0, 50);
    w->set_base_velocity(Vec3(v_push, 0, 0), Vec3::Zero());
    Seen r;
    for (int i = 0; i < 100; ++i) w->step();
    r.X_rest = w->body_state(1).X_WB;
    for (const Contact& c : w->contacts())
      if (c.body_a == 1 || c.body_b == 1) r.weight_N += (c.body_a == 1 ? 1.0 : -1.0) * c.f_a_W.z();
    for (int i = 0; i < 70; ++i) w->step();
    r.X_still = w->body_state(1).X_WB;
    for (int i = 0; i < 130; ++i) w->step();  // touched after ~180 ms, then pushed for ~120 ms
    r.v_pushed = w->body_state(1).v_WB.x();
    r.X_pushed = w->body_state(1).X_WB;
    return r;
  };
  const Seen slept = run("20"), awake = run("0");
  EXPECT_EQ(slept.X_still.matrix(), slept.X_rest.matrix()) << "asleep: not solved, not moved";
  EXPECT_NE(awake.X_still.matrix(), awake.X_rest.matrix()) << "never asleep: solved every step (so the above is not vacuous)";
  EXPECT_NEAR(slept.weight_N, m * g, 0.01 * m * g) << "its contacts still carry its weight";
  EXPECT_NEAR(slept.v_pushed, v_push, 0.1 * v_push) << "woken by the finger and pushed along";
  EXPECT_NEAR(slept.v_pushed, awake.v_pushed, 0.02 * v_push) << "pushed as a part that never slept";
  EXPECT_NEAR(slept.X_pushed.translation().z(), slept.X_rest.translation().z(), 1e-5) << "and still on its fixture, which carries it again";
}

// The whole world asleep: a cube pinched and lifted, the base stopped, everything still — a step
// is then nothing, the cube stays where it is with its weight on the fingers' friction; the
// next move of the base wakes it, and the cube goes along.
TEST(OdeSleep, APartHeldStillSleepsWithTheHandUntilTheHandMoves) {
  const auto engine = Registry::global().create<Engine>("ode");
  const double m = 0.05;
  const std::vector<Pose> X = pinch_poses(make_pose(Vec3(0, 0, 0.0005), Vec3::Zero()), make_pose(Vec3(0, 0, 0.015), Vec3::Zero()));
  ModelDesc d = cube_pinch(X);
  d.material = {0.4, 0.4, 0.4, 0};
  const std::unique_ptr<World> w = engine->compile(d)->make_world();
  w->reset(X);
  w->set_finger_motor(0.02, 10);  // 2 μ F = 8 N against 0.49 N
  for (int i = 0; i < 300; ++i) w->step();
  auto lift = [&](double v_m_s, int steps) {
    w->set_base_velocity(Vec3(0, 0, v_m_s), Vec3::Zero());
    for (int i = 0; i < steps; ++i) w->step();
    w->set_base_velocity(Vec3::Zero(), Vec3::Zero());
  };
  const double z0 = w->body_state(1).X_WB.translation().z();
  lift(0.05, 100);  // 5 mm up
  for (int i = 0; i < 200; ++i) w->step();
  const Pose X_held = w->body_state(1).X_WB;
  for (int i = 0; i < 300; ++i) w->step();
  EXPECT_EQ(w->body_state(1).X_WB.matrix(), X_held.matrix()) << "asleep with the hand: not moved";
  double up_N = 0;
  for (const Contact& c : w->contacts()) {
    EXPECT_NE(std::min(c.body_a, c.body_b), 0) << "lifted off the slab";
    if (c.body_a == 1 || c.body_b == 1) up_N += (c.body_a == 1 ? 1.0 : -1.0) * c.f_a_W.z();
  }
  EXPECT_NEAR(up_N, m * g, 0.01 * m * g) << "the fingers' friction carries its weight";
  EXPECT_NEAR(X_held.translation().z() - z0, 0.005, 0.0005) << "lifted with the hand";
  lift(0.05, 100);  // the next move wakes it: 5 mm more
  EXPECT_NEAR(w->body_state(1).X_WB.translation().z() - X_held.translation().z(), 0.005, 0.0005) << "woken by the hand's move";
}

// The cube of cube_pinch on ODE with μ 0.4, gripped on its slab at 10 N (2 μ F = 8 N against
// its 0.49 N of weight), `sleep_steps` as given.
std::unique_ptr<World> gripped_cube(const std::vector<Pose>& X, const std::string& sleep_steps) {
  ModelDesc d = cube_pinch(X);
  d.material = {0.4, 0.4, 0.4, 0};
  d.settings = {{"sleep_steps", sleep_steps}};
  std::unique_ptr<World> w = Registry::global().create<Engine>("ode")->compile(d)->make_world();
  w->reset(X);
  w->set_finger_motor(0.02, 10);
  for (int i = 0; i < 300; ++i) w->step();
  return w;
}
// The hand moved along z at v for one step, its velocity set as the grasp protocol sets it: a
// difference of positions (rounding changes it a little from step to step).
void step_hand_along_z(World& w, double v_m_s, int i) {
  const double dt = 0.001;
  w.set_base_velocity(Vec3(0, 0, (v_m_s * (i + 1) * dt - v_m_s * i * dt) / dt), Vec3::Zero());
  w.step();
}
Pose X_GO(const World& w) { return w.body_state(2).X_WB.inverse() * w.body_state(1).X_WB; }

// Sleep while the hand moves (docs/engines.md, ODE): a cube pinched and lifted at a constant
// speed is, once it is still in the fingers, the world at rest seen from a frame moving with the
// hand; carried along unsolved, it must end where a world solved at every step ends, its
// contacts carrying its weight, and wake as the hand stops.
TEST(OdeSleep, APartLiftedAtAConstantSpeedIsCarriedAsleepByTheHand) {
  const double m = 0.05;
  const std::vector<Pose> X = pinch_poses(make_pose(Vec3(0, 0, 0.0005), Vec3::Zero()), make_pose(Vec3(0, 0, 0.015), Vec3::Zero()));
  struct Seen {
    Pose X_GO_early, X_GO_late, X_WO_lifted, X_WO_held;
    double up_N = 0;
  };
  auto run = [&](const std::string& sleep_steps) {
    const std::unique_ptr<World> w = gripped_cube(X, sleep_steps);
    Seen r;
    for (int i = 0; i < 400; ++i) {  // 20 mm up at 0.05 m/s
      step_hand_along_z(*w, 0.05, i);
      if (i == 199) r.X_GO_early = X_GO(*w);
    }
    r.X_GO_late = X_GO(*w);
    r.X_WO_lifted = w->body_state(1).X_WB;
    for (const Contact& c : w->contacts())
      if (c.body_a == 1 || c.body_b == 1) r.up_N += (c.body_a == 1 ? 1.0 : -1.0) * c.f_a_W.z();
    w->set_base_velocity(Vec3::Zero(), Vec3::Zero());
    for (int i = 0; i < 200; ++i) w->step();
    r.X_WO_held = w->body_state(1).X_WB;
    return r;
  };
  const Seen slept = run("20"), awake = run("0");
  EXPECT_LT((slept.X_GO_late.matrix() - slept.X_GO_early.matrix()).norm(), 1e-12) << "carried asleep: not solved, not moved in the hand";
  EXPECT_GT((awake.X_GO_late.matrix() - awake.X_GO_early.matrix()).norm(), 0.0) << "never asleep: solved every step (so the above is not vacuous)";
  EXPECT_NEAR(slept.X_WO_lifted.translation().z() - X[1].translation().z(), 0.02, 0.0005) << "lifted with the hand";
  EXPECT_LT((slept.X_WO_lifted.translation() - awake.X_WO_lifted.translation()).norm(), 1e-5) << "where the world solved at every step is";
  EXPECT_NEAR(slept.up_N, m * g, 0.01 * m * g) << "the fingers' friction carries its weight";
  EXPECT_LT((slept.X_WO_held.translation() - awake.X_WO_held.translation()).norm(), 1e-5) << "woken by the stop, held as never asleep";
}

// A world carried asleep wakes in the step a body that moves touches one that does not: a cube
// pinched, lifted 5 mm off the slab and lowered at a constant speed reaches the slab and must stop on
// it, sliding up in the fingers as the hand goes on down, as in a world solved at every step.
TEST(OdeSleep, APartCarriedAsleepWakesWhenItMeetsTheFixture) {
  const std::vector<Pose> X = pinch_poses(make_pose(Vec3(0, 0, 0.0005), Vec3::Zero()), make_pose(Vec3(0, 0, 0.015), Vec3::Zero()));
  struct Seen {
    Pose X_GO_early, X_GO_late, X_WO_end;
  };
  auto run = [&](const std::string& sleep_steps) {
    const std::unique_ptr<World> w = gripped_cube(X, sleep_steps);
    w->set_base_velocity(Vec3(0, 0, 0.05), Vec3::Zero());  // 5 mm up
    for (int i = 0; i < 100; ++i) w->step();
    w->set_base_velocity(Vec3::Zero(), Vec3::Zero());
    for (int i = 0; i < 100; ++i) w->step();
    Seen r;
    for (int i = 0; i < 265; ++i) {  // 5.3 mm down at 0.02 m/s: the cube meets the slab after ~5 mm
      step_hand_along_z(*w, -0.02, i);
      if (i == 100) r.X_GO_early = X_GO(*w);
      if (i == 200) r.X_GO_late = X_GO(*w);
    }
    r.X_WO_end = w->body_state(1).X_WB;
    return r;
  };
  const Seen slept = run("20"), awake = run("0");
  EXPECT_LT((slept.X_GO_late.matrix() - slept.X_GO_early.matrix()).norm(), 1e-12) << "carried asleep on the way down";
  EXPECT_GT(slept.X_WO_end.translation().z(), 0.015 - 1e-4) << "stopped on the slab, not through it";
  EXPECT_LT((slept.X_WO_end.translation() - awake.X_WO_end.translation()).norm(), 2e-5) << "as in a world solved at every step";
}

TEST_P(EnginePhysics, FreeFallIsHalfGTSquared) {
  ModelDesc d;
  d.time_step_s = 0.001;
  d.bodies.push_back(fixture_body());
  d.bodies.push_back(cube_body(0.03, 0.05, make_pose(Vec3(0, 0, 1), Vec3::Zero())));
  d.contact_model = contact_model_for(d, {nullptr, box_field(Vec3::Constant(0.015))});
  auto w = engine_->build(d);
  const int n = 500;
  for (int i = 0; i < n; ++i) w->step();
  const double t = n * 0.001;
  const double fall = 1.0 - w->body_state(1).X_WB.translation().z();
  EXPECT_NEAR(fall, 0.5 * g * t * t, 0.01 * 0.5 * g * t * t);
  EXPECT_NEAR(-w->body_state(1).v_WB.z(), g * t, 0.01 * g * t);
}

TEST_P(EnginePhysics, UnknownSettingRefusedWithKnownOnes) {
  ModelDesc d = incline(0, 0.4);
  d.settings["no_such_setting"] = "1";
  try {
    engine_->build(d);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_setting"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("known"), std::string::npos);
  }
}

// Each setting is declared once (sdk/engine_settings.hpp): the defaults an engine reports are
// what it uses when a key is omitted, so writing them all out changes nothing, bit for bit — a
// default written twice (a field initializer beside the reported text) could disagree. The
// block slides on the incline above its friction angle for 0.2 s, with every contact force.
TEST_P(EnginePhysics, ItsReportedDefaultSettingsAreTheOnesItUses) {
  const double theta = std::atan(0.4) + 3 * std::numbers::pi / 180;
  auto trajectory = [&](const std::map<std::string, std::string>& settings) {
    ModelDesc d = incline(theta, 0.4);
    d.settings = settings;
    auto w = engine_->build(d);
    std::vector<double> out;
    for (int i = 0; i < 200; ++i) {
      w->step();
      const BodyState s = w->body_state(1);
      out.insert(out.end(), s.X_WB.matrix().data(), s.X_WB.matrix().data() + 16);
      out.insert(out.end(), s.v_WB.data(), s.v_WB.data() + 3);
      for (const Contact& c : w->contacts()) out.insert(out.end(), c.f_a_W.data(), c.f_a_W.data() + 3);
    }
    return out;
  };
  const std::map<std::string, std::string> defaults = engine_->default_settings();
  ASSERT_FALSE(defaults.empty());
  const std::vector<double> omitted = trajectory({}), written = trajectory(defaults);
  ASSERT_EQ(omitted.size(), written.size());
  EXPECT_TRUE(omitted == written) << "the engine's defaults, written out, change its trajectory";
  // and a setting out of its declared range is refused naming the key and the range
  for (const auto& [key, value] : defaults) {
    if (parse_number(value)) {
      ModelDesc d = incline(0, 0.4);
      d.settings[key] = "1e30";
      try {
        engine_->build(d);
        ADD_FAILURE() << key << " = 1e30 was accepted";
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("settings." + key), std::string::npos) << e.what();
      }
    }
  }
}

// A world started over with reset() steps exactly as a world just made (sdk/engine.hpp), whatever
// it simulated before: otherwise a grasp's numbers would depend on which grasps its thread ran
// first, and a batch's on the thread count. A gripper pinches a 30 mm cube on a slab and lifts
// it (contacts, friction, the drive, the kinematic base all carry state); the trajectory — every
// body's pose and velocity, the finger positions, every contact with its force — is compared bit
// for bit: a world's first run, its run after a different grasp, and a second world's run.
TEST_P(EnginePhysics, ResetWorldStepsBitForBitAsANewWorld) {
  const Pose X_WO = make_pose(Vec3(0, 0, 0.015), Vec3::Zero());
  // off-centre by 1 mm, so that one finger touches first and the rack works
  const std::vector<Pose> A = pinch_poses(make_pose(Vec3(0.001, 0, 0), Vec3::Zero()), X_WO);
  // the other grasp: the gripper off-centre and turned, the cube where it was; it is not lifted,
  // so it ends with the cube on the slab at A's pose, touching where A starts touching
  const std::vector<Pose> B = pinch_poses(make_pose(Vec3(-0.0015, -0.002, 0), Vec3(0, 0, 0.1)), X_WO);
  const std::shared_ptr<const Model> model = engine_->compile(cube_pinch(A));

  // close for 0.07 s at 50 mm/s with 10 N, then lift at 50 mm/s for 0.06 s (or stay)
  auto run = [&](World& w, const std::vector<Pose>& X_WB, bool lift = true) {
    w.reset(X_WB);
    std::vector<double> out;
    auto put = [&](const auto& m) { out.insert(out.end(), m.data(), m.data() + m.size()); };
    w.set_finger_motor(0.05, 10);
    for (int i = 0; i < 130; ++i) {
      if (i == 70 && lift) w.set_base_velocity(Vec3(0, 0, 0.05), Vec3::Zero());
      w.step();
      for (int b = 0; b < 5; ++b) {
        const BodyState st = w.body_state(b);
        put(st.X_WB.matrix());
        put(st.v_WB);
        put(st.w_WB);
      }
      out.push_back(w.finger_position(0));
      out.push_back(w.finger_position(1));
      for (const Contact& c : w.contacts()) {
        put(c.p_W);
        put(c.f_a_W);
      }
    }
    return out;
  };
  const std::unique_ptr<World> w1 = model->make_world(), w2 = model->make_world();
  const std::vector<double> first = run(*w1, A);
  const std::vector<double> other = run(*w1, B, false);
  const std::vector<double> again = run(*w1, A);
  const std::vector<double> fresh = run(*w2, A);
  EXPECT_GT(w1->body_state(1).X_WB.translation().z(), 0.015 + 0.002) << "the pinch should lift the cube";
  EXPECT_NE(first, other);
  EXPECT_TRUE(first == again) << "a world reset after another grasp steps differently from its first run";
  EXPECT_TRUE(first == fresh) << "a reset world steps differently from a new world of the same model";
}

TEST_P(EnginePhysics, FingerPositionPlacesBothFingersAlongTheClosingAxis) {
  // the gripper turned 0.3 rad about z, so that its closing axis is not a world axis; each finger
  // placed 4 mm from open moves 4 mm towards the other, turning not at all
  const std::vector<Pose> X = pinch_poses(make_pose(Vec3(0.001, 0, 0), Vec3(0, 0, 0.3)), make_pose(Vec3(0, 0, 0.015), Vec3::Zero()));
  const std::unique_ptr<World> w = engine_->compile(cube_pinch(X))->make_world();
  w->reset(X);
  w->set_finger_position(0.004);
  const Vec3 x_W = X[2].linear() * Vec3::UnitX();  // the base's closing axis: left closes along +x
  const Vec3 p_left = X[3].translation() + 0.004 * x_W, p_right = X[4].translation() - 0.004 * x_W;
  EXPECT_LT((w->body_state(3).X_WB.translation() - p_left).norm(), 1e-6);
  EXPECT_LT((w->body_state(4).X_WB.translation() - p_right).norm(), 1e-6);
  EXPECT_LT((w->body_state(3).X_WB.linear() - X[3].linear()).norm(), 1e-6);
  EXPECT_LT((w->body_state(4).X_WB.linear() - X[4].linear()).norm(), 1e-6);
  EXPECT_NEAR(w->finger_position(0), 0.004, 1e-6);
  EXPECT_NEAR(w->finger_position(1), 0.004, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(AllEngines, EnginePhysics, ::testing::ValuesIn(test::engine_names()), test::engine_param_name);

// The per-engine suites run over the engines the registry finds, so an engine plugin that fails
// to load (a missing symbol, a stale API version) would lose its cases without a failure. CMake
// passes the engines this build made (FF_ENGINES_BUILT): each must load, be among the suites'
// parameters, and have its analytic, grasp and contact-physics cases registered in this binary.
TEST(EngineCoverage, EveryEngineBuiltLoadsAndHasItsPhysicsCases) {
  const std::vector<std::string> built = comma_list(FF_ENGINES_BUILT);
  ASSERT_FALSE(built.empty()) << "CMake passed no engine";
  const std::vector<std::string> params = test::engine_names();
  std::string refused;
  for (const PluginRefusal& r : Registry::global().refusals()) refused += "\n  " + r.path.string() + ": " + r.reason;
  for (const std::string& name : built) {
    SCOPED_TRACE(name);
    EXPECT_NE(Registry::global().find(PluginKind::Engine, name), nullptr) << "engine plugin not loaded; refusals:" << refused;
    EXPECT_NE(std::find(params.begin(), params.end(), name), params.end());
    std::map<std::string, int> cases;  // per suite, this engine's cases
    const ::testing::UnitTest& ut = *::testing::UnitTest::GetInstance();
    for (int i = 0; i < ut.total_test_suite_count(); ++i) {
      const ::testing::TestSuite& suite = *ut.GetTestSuite(i);
      for (int j = 0; j < suite.total_test_count(); ++j) {
        const std::string test = suite.GetTestInfo(j)->name();
        if (test.size() > name.size() && test.compare(test.size() - name.size() - 1, std::string::npos, "/" + name) == 0)
          ++cases[suite.name()];
      }
    }
    for (const char* suite : {"AllEngines/EnginePhysics", "AllEngines/EngineGrasp", "AllEngines/ContactPhysics"})
      EXPECT_GE(cases[suite], 3) << suite << " has " << cases[suite] << " cases for " << name;
  }
}
