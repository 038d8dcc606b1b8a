// How core's grasp protocol classifies the end of the hold, independent of any physics engine:
// a scripted world carries the object with the gripper once the fingers have closed, and
// reports finger–object contacts by a pattern. A rigid-contact solver can lose a resting
// contact for single steps (it pushes a point exactly out of penetration); an object that
// really left a finger has no contact with it for the whole end of the hold.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <sstream>

#include "fingerforge/grasp.hpp"
#include "fingerforge/meshes.hpp"
#include "test_support.hpp"

using namespace ff;

namespace {

// Whether finger f (0 left, 1 right) touches the object at step h of the hold (h = 0 the first
// step after the lift), given the hold's length in steps.
using TouchPattern = std::function<bool(int f, long h, long hold_steps)>;

class ScriptedWorld final : public World {
 public:
  ScriptedWorld(const ModelDesc& d, TouchPattern touch, long hold_steps)
      : d_(d), touch_(std::move(touch)), hold_steps_(hold_steps), X_(d.initial_poses()) {
    for (std::size_t i = 0; i < d.bodies.size(); ++i)
      if (d.bodies[i].role == BodyRole::Object) object_ = static_cast<int>(i);
  }
  void set_base_velocity(const Vec3& v, const Vec3&) override {
    if (v.z() > 0) lifting_ = true;
    else if (lifting_ && v.norm() == 0) holding_ = true;
    v_ = v;
  }
  void set_finger_motor(double speed, double) override { speed_ = speed; }
  void set_finger_position(double q) override { q_ = q; }
  void set_body_pose(int body, const Pose& X) override { X_[body] = X; }
  void reset(const std::vector<Pose>& X_WB) override {
    X_ = X_WB;
    v_ = Vec3::Zero();
    speed_ = q_ = 0;
    lifting_ = holding_ = attached_ = false;
    hold_step_ = 0;
    contacts_.clear();
  }
  void step() override {
    contacts_.clear();
    if (d_.base < 0) return;  // settling on the fixture: no gripper, nothing moves
    X_[d_.base].translation() += v_ * d_.time_step_s;
    // the fingers stop where they meet the object, a quarter of their travel in
    q_ = std::min(0.25 * d_.travel_m, std::max(0.0, q_ + speed_ * d_.time_step_s));
    const bool closed = q_ >= 0.25 * d_.travel_m;
    if (closed && !attached_) {
      attached_ = true;
      X_BO_ = X_[d_.base].inverse() * X_[object_];
    }
    if (attached_) X_[object_] = X_[d_.base] * X_BO_;
    if (closed)
      for (int f = 0; f < 2; ++f) {
        if (holding_ && !touch_(f, hold_step_, hold_steps_)) continue;
        Contact c;
        c.body_a = f == 0 ? d_.finger_left : d_.finger_right;
        c.body_b = object_;
        c.p_W = X_[object_].translation();
        c.depth_m = 1e-5;
        contacts_.push_back(c);
      }
    if (holding_) ++hold_step_;
  }
  BodyState body_state(int body) const override {
    BodyState s;
    s.X_WB = d_.base >= 0 && (body == d_.finger_left || body == d_.finger_right) ? X_[d_.base] : X_[body];
    return s;
  }
  double finger_position(int) const override { return q_; }
  const std::vector<Contact>& contacts() const override { return contacts_; }

 private:
  ModelDesc d_;
  TouchPattern touch_;
  long hold_steps_;
  std::vector<Pose> X_;
  int object_ = -1;
  Vec3 v_ = Vec3::Zero();
  double speed_ = 0, q_ = 0;
  bool lifting_ = false, holding_ = false, attached_ = false;
  long hold_step_ = 0;
  Pose X_BO_ = Pose::Identity();
  std::vector<Contact> contacts_;
};

class ScriptedModel final : public Model {
 public:
  ScriptedModel(const ModelDesc& d, TouchPattern t, long hold_steps) : d_(d), touch_(std::move(t)), hold_steps_(hold_steps) {}
  const ModelDesc& desc() const override { return d_; }
  std::unique_ptr<World> make_world() const override { return std::make_unique<ScriptedWorld>(d_, touch_, hold_steps_); }

 private:
  ModelDesc d_;
  TouchPattern touch_;
  long hold_steps_;
};

class ScriptedEngine final : public Engine {
 public:
  ScriptedEngine(TouchPattern t, long hold_steps) : touch_(std::move(t)), hold_steps_(hold_steps) {}
  std::map<std::string, std::string> default_settings() const override { return {}; }
  std::string contact_handling() const override { return "scripted (test)"; }
  std::shared_ptr<const Model> compile(const ModelDesc& d) const override { return std::make_shared<ScriptedModel>(d, touch_, hold_steps_); }

 private:
  TouchPattern touch_;
  long hold_steps_;
};

// The cube's nominal grasp on the scripted world; `extra` is appended to its scenario text.
GraspRecord nominal_with(const TouchPattern& touch, const std::string& extra = "") {
  std::ifstream in(test::scenario("cube"));
  std::stringstream text;
  text << in.rdbuf() << extra;
  const Scenario s = parse_scenario(text.str(), test::scenario("cube"));
  const long hold_steps = std::lround(s.protocol.hold_s / s.protocol.time_step_s);
  const TriMesh object = load_solid(s.object.mesh, "object");
  const auto model = std::make_shared<const GraspModel>(compile_model(s, base_fingers(s), &object));
  const ScriptedEngine engine(touch, hold_steps);
  const GraspSimulator sim(engine, model, {});
  return sim.run(s.X_OT_nominal);
}

}  // namespace

TEST(GraspProtocol, AContactThatFlickersStepToStepIsStillHeld) {
  // the left finger's contact present every third step only, the right one's always
  const GraspRecord r = nominal_with([](int f, long h, long) { return f == 1 || h % 3 == 0; });
  EXPECT_TRUE(r.held()) << r.reason;
  // the contacts at hold are those of a step in which both fingers touched
  int per_finger[2] = {0, 0};
  for (const Contact& c : r.contacts_at_hold) ++per_finger[c.body_a == 4 ? 1 : 0];
  EXPECT_EQ(per_finger[0], 1);
  EXPECT_EQ(per_finger[1], 1);
}

TEST(GraspProtocol, AFingerGoneForTheEndOfTheHoldLostContact) {
  // no left contact in the last 25 steps (the window is 20): lost
  const GraspRecord lost = nominal_with([](int f, long h, long n) { return f == 1 || h < n - 25; });
  EXPECT_EQ(lost.outcome, Outcome::Failure);
  EXPECT_EQ(lost.reason, "dropped: the object lost contact with the left finger");
  const GraspRecord right = nominal_with([](int f, long h, long n) { return f == 0 || h < n - 25; });
  EXPECT_EQ(right.reason, "dropped: the object lost contact with the right finger");
  // gone for the last 15 steps only: touched within the window, held
  const GraspRecord brief = nominal_with([](int f, long h, long n) { return f == 1 || h < n - 15; });
  EXPECT_TRUE(brief.held()) << brief.reason;
}

TEST(GraspProtocol, PhaseCostsAddUpToTheGrasp) {
  // the cube scenario's protocol: approach 20 mm at 100 mm/s with 50 ms ramps (0.25 s), lift
  // 50 mm the same way (0.55 s), hold 0.5 s, at 1 ms steps; place takes no step
  const GraspRecord r = nominal_with([](int, long, long) { return true; });
  ASSERT_TRUE(r.held()) << r.reason;
  const auto cost = [&](GraspPhase p) { return r.phase_cost[static_cast<int>(p)]; };
  EXPECT_EQ(cost(GraspPhase::Place).steps, 0);
  EXPECT_EQ(cost(GraspPhase::Approach).steps, 250);
  EXPECT_GT(cost(GraspPhase::Close).steps, 20);  // at least the 20 ms the hand must rest
  EXPECT_EQ(cost(GraspPhase::Lift).steps, 550);
  EXPECT_EQ(cost(GraspPhase::Hold).steps, 500);
  long steps = 0;
  double wall_ms = 0;
  for (const PhaseCost& c : r.phase_cost) {
    EXPECT_GE(c.wall_ms, 0);
    steps += c.steps;
    wall_ms += c.wall_ms;
  }
  EXPECT_EQ(steps, r.steps);
  EXPECT_LE(wall_ms, r.wall_ms);
  EXPECT_GT(wall_ms, 0.5 * r.wall_ms);  // the phases are the grasp, not a part of it
}

// The windows are times, not step counts: at a 2 ms step the 20 ms window is 10 steps, so a
// finger gone for the last 15 steps (30 ms) has lost the object, and one gone for 8 (16 ms) has not.
TEST(GraspProtocol, TheTouchWindowIsTwentyMillisecondsWhateverTheStep) {
  const std::string step_2ms = "protocol: {time_step_ms: 2}\n";
  const GraspRecord lost = nominal_with([](int f, long h, long n) { return f == 1 || h < n - 15; }, step_2ms);
  EXPECT_EQ(lost.reason, "dropped: the object lost contact with the left finger");
  const GraspRecord brief = nominal_with([](int f, long h, long n) { return f == 1 || h < n - 8; }, step_2ms);
  EXPECT_TRUE(brief.held()) << brief.reason;
}
