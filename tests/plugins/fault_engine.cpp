// Engines that misbehave on purpose, for the fault-injection tests. A kinematic stand-in
// world: static bodies stay, the base follows its commanded velocity, the fingers follow
// their motor. Once the base has moved (so settling is unaffected), the fault named by
// FF_FAULT strikes: "nan" returns NaN poses, "throw" throws from step(), "restless" makes the
// fingers jitter forever so that they never come to rest; "featureless" lacks the features the
// grasp protocol needs.
#include <cmath>
#include <stdexcept>

#include "fingerforge/sdk/engine.hpp"
#include "fingerforge/sdk/plugin.hpp"

namespace {

class FaultWorld final : public ff::World {
 public:
  explicit FaultWorld(const ff::ModelDesc& d) : d_(d), X_(d.initial_poses()) {}
  void reset(const std::vector<ff::Pose>& X_WB) override {
    X_ = X_WB;
    v_ = ff::Vec3::Zero();
    speed_ = q_ = 0;
    steps_ = 0;
    moved_ = false;
  }
  void set_base_velocity(const ff::Vec3& v, const ff::Vec3&) override {
    v_ = v;
    if (v.norm() > 0) moved_ = true;
  }
  void set_finger_motor(double speed, double) override { speed_ = speed; }
  void set_finger_position(double q) override { q_ = q; }
  void set_body_pose(int body, const ff::Pose& X) override { X_[body] = X; }
  void step() override {
    ++steps_;
    if (moved_ && std::string(FF_FAULT) == "throw" && steps_ > 50) throw std::runtime_error("injected engine fault");
    X_[d_.base].translation() += v_ * d_.time_step_s;
    q_ = std::min(d_.travel_m, std::max(0.0, q_ + speed_ * d_.time_step_s));
    if (moved_ && std::string(FF_FAULT) == "restless") q_ = (steps_ % 2 ? 0.2 : 0.8) * d_.travel_m;
  }
  ff::BodyState body_state(int body) const override {
    ff::BodyState s;
    s.X_WB = X_[body];
    if (body == d_.finger_left || body == d_.finger_right) s.X_WB = X_[d_.base];
    if (moved_ && std::string(FF_FAULT) == "nan" && steps_ > 50) s.X_WB.translation().x() = std::nan("");
    return s;
  }
  double finger_position(int) const override { return q_; }
  const std::vector<ff::Contact>& contacts() const override { return contacts_; }

 private:
  ff::ModelDesc d_;
  std::vector<ff::Pose> X_;
  ff::Vec3 v_ = ff::Vec3::Zero();
  double speed_ = 0, q_ = 0;
  long steps_ = 0;
  bool moved_ = false;
  std::vector<ff::Contact> contacts_;
};

class FaultModel final : public ff::Model {
 public:
  explicit FaultModel(const ff::ModelDesc& d) : d_(d) {}
  const ff::ModelDesc& desc() const override { return d_; }
  std::unique_ptr<ff::World> make_world() const override { return std::make_unique<FaultWorld>(d_); }

 private:
  ff::ModelDesc d_;
};

class FaultEngine final : public ff::Engine {
 public:
  std::map<std::string, std::string> default_settings() const override { return {}; }
  std::string contact_handling() const override { return "none (fault injection)"; }
  std::shared_ptr<const ff::Model> compile(const ff::ModelDesc& d) const override { return std::make_shared<FaultModel>(d); }
};

// The grasp protocol's features (engine_features.hpp): this stand-in does move its base as told
// and close both fingers with one motor. "featureless" declares none, so that core's refusal of
// an engine without them is tested; it never gets to step.
#ifdef FF_FAULT_FEATURELESS
const char* const kCaps[] = {"fault-injection", nullptr};
#else
const char* const kCaps[] = {"fault-injection", "kinematic-base", "coupled-fingers", nullptr};
#endif

}  // namespace

FINGERFORGE_PLUGIN(FF_PLUGIN_ENGINE, "fault-" FF_FAULT, "1.0", "an engine that fails on purpose", FaultEngine, kCaps)
