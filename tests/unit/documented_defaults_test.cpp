// Every default docs/scenario.md states for a plain number or word is the parser's: a scenario
// without that field (the cube's required fields only) gets exactly the documented value. The
// table is read from the page itself, so a default changed in one place and not the other fails
// here, naming the field.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <vector>

#include "fingerforge/scenario.hpp"
#include "fingerforge/units.hpp"
#include "test_support.hpp"

using namespace ff;

namespace {

// The cube scenario's required fields and nothing else.
const char* const kRequiredOnly = R"(name: minimal
object:
  mesh: cube.scad
  mass_g: 50
fixture:
  mesh: ../common/plate.scad
gripper:
  urdf: ../common/parallel_gripper.urdf
fingers:
  base:
    left:  {shape: block, size_mm: [10, 20, 50]}
    right: {shape: block, size_mm: [10, 20, 50]}
grasp:
  nominal: {xyz_mm: [0, 0, 20], rpy_deg: [180, 0, 0]}
)";

// docs/scenario.md's tables: the first field of each row (`a.b`) and its default column (the
// third; "\|" inside a cell is a literal bar). Read by hand: std::regex trips GCC 12's
// maybe-uninitialized warning under the sanitizers.
std::map<std::string, std::string> documented_defaults() {
  std::ifstream in(test::source_dir() / "docs" / "scenario.md");
  std::map<std::string, std::string> out;
  std::string line;
  auto trim = [](std::string t) {
    t.erase(0, t.find_first_not_of(' '));
    t.erase(t.find_last_not_of(' ') + 1);
    return t;
  };
  while (std::getline(in, line)) {
    if (line.rfind("| `", 0) != 0) continue;
    const std::size_t close = line.find('`', 3);
    if (close == std::string::npos) continue;
    std::vector<std::string> cells{""};
    for (std::size_t i = 1; i < line.size(); ++i) {
      if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
        cells.back() += '|';
        ++i;
      } else if (line[i] == '|') {
        cells.emplace_back();
      } else {
        cells.back() += line[i];
      }
    }
    if (cells.size() < 4) continue;
    out[line.substr(3, close - 3)] = trim(cells[2]);
  }
  return out;
}

struct Check {
  std::string field;
  std::function<double(const Scenario&)> value;  // in the documented unit
};
struct Word {
  std::string field;
  std::function<std::string(const Scenario&)> value;
};

}  // namespace

TEST(DocumentedDefaults, EveryNumberAndWordIsTheParsers) {
  const auto docs = documented_defaults();
  ASSERT_GT(docs.size(), 40u) << "docs/scenario.md's tables were not found";
  const Scenario s = parse_scenario(kRequiredOnly, test::scenario("cube"));
  using namespace units;
  const std::vector<Check> numbers = {
      {"seed", [](const Scenario& x) { return double(x.seed); }},
      {"contact.voxel_mm", [](const Scenario& x) { return x.contact.field.voxel_m * kMToMm; }},
      {"contact.sample_spacing_mm", [](const Scenario& x) { return x.contact.field.sample_spacing_m * kMToMm; }},
      {"contact.interior_band_mm", [](const Scenario& x) { return x.contact.field.interior_band_m * kMToMm; }},
      {"contact.points_per_pair", [](const Scenario& x) { return double(x.contact.points_per_pair); }},
      {"material.friction_finger_object", [](const Scenario& x) { return x.material.mu_finger_object; }},
      {"material.restitution", [](const Scenario& x) { return x.material.restitution; }},
      {"gripper.closed_gap_mm", [](const Scenario& x) { return x.gripper.closed_gap_m * kMToMm; }},
      {"fingers.tcp_depth_mm", [](const Scenario& x) { return x.fingers.tcp_depth_m * kMToMm; }},
      {"fingers.min_wall_mm", [](const Scenario& x) { return x.fingers.min_wall_m * kMToMm; }},
      {"fingers.wall_check_cell_mm", [](const Scenario& x) { return x.fingers.wall_check_cell_m * kMToMm; }},
      {"protocol.time_step_ms", [](const Scenario& x) { return x.protocol.time_step_s * 1e3; }},
      {"protocol.settle_s", [](const Scenario& x) { return x.protocol.settle_s; }},
      {"protocol.approach_mm", [](const Scenario& x) { return x.protocol.approach_distance_m * kMToMm; }},
      {"protocol.approach_speed_mm_s", [](const Scenario& x) { return x.protocol.approach_speed_m_s * kMToMm; }},
      {"protocol.close_speed_mm_s", [](const Scenario& x) { return x.protocol.close_speed_m_s * kMToMm; }},
      {"protocol.rest_speed_mm_s", [](const Scenario& x) { return x.protocol.rest_speed_m_s * kMToMm; }},
      {"protocol.rest_timeout_s", [](const Scenario& x) { return x.protocol.rest_timeout_s; }},
      {"protocol.hold_s", [](const Scenario& x) { return x.protocol.hold_s; }},
      {"protocol.max_penetration_mm", [](const Scenario& x) { return x.protocol.max_penetration_m * kMToMm; }},
      {"protocol.max_speed_m_s", [](const Scenario& x) { return x.protocol.max_speed_m_s; }},
      {"protocol.drop_distance_mm", [](const Scenario& x) { return x.protocol.drop_distance_m * kMToMm; }},
      {"alignment.w_lin", [](const Scenario& x) { return x.alignment.w_lin; }},
      {"alignment.w_ang", [](const Scenario& x) { return x.alignment.w_ang; }},
      {"alignment.epsilon", [](const Scenario& x) { return x.alignment.epsilon; }},
      {"quality.stress_limit_mpa", [](const Scenario& x) { return x.quality.stress_limit_Pa * 1e-6; }},
      {"quality.volume_limit_cm3", [](const Scenario& x) { return x.quality.volume_limit_m3 * 1e6; }},
      {"optimizer.budget", [](const Scenario& x) { return double(x.optimizer.budget); }},
      {"optimizer.tolerance", [](const Scenario& x) { return x.optimizer.tolerance; }},
      {"optimizer.initial_step", [](const Scenario& x) { return x.optimizer.initial_step; }},
  };
  for (const Check& c : numbers) {
    ASSERT_TRUE(docs.count(c.field)) << c.field << ": not in docs/scenario.md's tables";
    const std::string& text = docs.at(c.field);
    double documented = 0;
    ASSERT_NO_THROW(documented = std::stod(text)) << c.field << ": default '" << text << "' is not a number";
    EXPECT_NEAR(c.value(s), documented, 1e-9 * std::max(1.0, std::abs(documented)))
        << c.field << ": docs/scenario.md says " << text << ", the parser gives " << c.value(s);
  }
  const std::vector<Word> words = {
      {"fingers.method", [](const Scenario& x) { return x.fingers.method; }},
      {"alignment.reference", [](const Scenario& x) { return x.alignment.reference; }},
      {"alignment.weights", [](const Scenario& x) { return x.alignment.weights; }},
      {"quality.objective", [](const Scenario& x) { return x.quality.objective; }},
      {"engine.name", [](const Scenario& x) { return engine_name_of(x); }},
      {"optimizer.name", [](const Scenario& x) { return x.optimizer.name + ", " + x.optimizer.algorithm; }},
  };
  for (const Word& w : words) {
    ASSERT_TRUE(docs.count(w.field)) << w.field << ": not in docs/scenario.md's tables";
    EXPECT_EQ(w.value(s), docs.at(w.field)) << w.field;
  }
  // the pairs documented in one row
  EXPECT_EQ(docs.at("protocol.lift_mm"), "50, 100");
  EXPECT_NEAR(s.protocol.lift_distance_m * units::kMToMm, 50, 1e-9);
  EXPECT_NEAR(s.protocol.lift_speed_m_s * units::kMToMm, 100, 1e-9);
  EXPECT_EQ(docs.at("quality.evaluation"), "100, 3, 8, uniform");
  EXPECT_EQ(s.quality.evaluation.grasps, 100);
  EXPECT_NEAR(s.quality.evaluation.position_m * units::kMToMm, 3, 1e-9);
  EXPECT_NEAR(s.quality.evaluation.angle_rad * units::kRadToDeg, 8, 1e-9);
  EXPECT_EQ(s.quality.evaluation.distribution, "uniform");
}
