// The fixture of the tests that run once per engine plugin found (physics, grasp, contact
// physics): the engine names to instantiate over, the engine under test, a simulator of a
// scenario on it, and a test-name suffix made from the engine's name.
#pragma once
#include <gtest/gtest.h>

#include <cctype>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "fingerforge/grasp.hpp"
#include "fingerforge/registry.hpp"

namespace ff::test {

inline std::vector<std::string> engine_names() {
  auto names = Registry::global().names(PluginKind::Engine);
  if (names.empty()) names.push_back("(none found)");
  return names;
}

inline std::string engine_param_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string n = info.param;
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}

/// Appends the test gripper to a model: a kinematic base and two 50 g fingers on sliders along
/// the base's x with 10 mm of travel, at poses X_WB[base], [base + 1], [base + 2] (left, right).
inline void add_test_gripper(ModelDesc& d, const std::vector<Pose>& X_WB, int base) {
  BodyDesc b;
  b.name = "gripper-base";
  b.role = BodyRole::GripperBase;
  b.dynamic = false;
  b.X_WB = X_WB[base];
  d.bodies.push_back(b);
  for (BodyRole role : {BodyRole::FingerLeft, BodyRole::FingerRight}) {
    BodyDesc f;
    f.name = to_string(role);
    f.role = role;
    f.mass_kg = 0.05;
    f.I_Bcm = Mat3::Identity() * 1e-5;
    f.X_WB = X_WB[base + (role == BodyRole::FingerLeft ? 1 : 2)];
    d.bodies.push_back(f);
  }
  d.base = base;
  d.finger_left = base + 1;
  d.finger_right = base + 2;
  d.closing_axis_B = Vec3::UnitX();
  d.travel_m = 0.01;
}

/// A simulator of scenario s with fingers f on an engine, with engine settings.
inline GraspSimulator simulator_for(const Engine& engine, const Scenario& s, FingerPair f,
                                    const std::map<std::string, std::string>& settings) {
  return GraspSimulator(engine, std::make_shared<const GraspModel>(compile_model(s, std::move(f))), settings);
}

class EngineTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    ASSERT_NE(Registry::global().find(PluginKind::Engine, GetParam()), nullptr) << "no engine plugin found";
    engine_ = Registry::global().create<Engine>(GetParam());
  }
  GraspSimulator simulator(const Scenario& s, FingerPair f) const { return simulator_for(*engine_, s, std::move(f), s.engine.settings); }
  bool engine_has(const char* capability) const { return Registry::global().find(PluginKind::Engine, GetParam())->has(capability); }
  PluginPtr<Engine> engine_{nullptr, nullptr};
};

}  // namespace ff::test
