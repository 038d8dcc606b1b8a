// Scenario parsing: the shipped scenarios match the paper; each kind of mistake is refused
// with file:line:column, the field's path and what was expected.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "fingerforge/sdk/error.hpp"
#include "fingerforge/meshes.hpp"
#include "fingerforge/gripper_preset.hpp"
#include "fingerforge/finger_design.hpp"
#include "fingerforge/scenario.hpp"
#include "fingerforge/units.hpp"
#include "test_support.hpp"

using namespace ff;

namespace {

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Parses the cube scenario with one textual replacement; the file keeps its folder so that
// relative paths still resolve.
void expect_error(const std::string& from, const std::string& to, const std::vector<std::string>& needles) {
  const auto file = test::scenario("cube");
  std::string text = read(file);
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  try {
    parse_scenario(text, file);
    FAIL() << "accepted: " << to;
  } catch (const InputError& e) {
    for (const auto& n : needles) EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what() << "\nmissing: " << n;
  }
}

}  // namespace

TEST(Scenario, CubeParsesToSi) {
  const Scenario s = load_scenario(test::scenario("cube"));
  EXPECT_EQ(s.name, "cube");
  EXPECT_DOUBLE_EQ(s.object.mass_kg, 0.05);
  EXPECT_NEAR(s.gripper.stroke_m, 0.040, 1e-12);
  EXPECT_DOUBLE_EQ(s.gripper.force_N, 50);
  EXPECT_NEAR(s.X_OT_nominal.translation().z(), 0.020, 1e-12);
  EXPECT_NEAR(s.X_OT_nominal.linear()(2, 2), -1, 1e-12);  // approach straight down
  EXPECT_EQ(s.sweep_grasp_count(), 10);
}

TEST(Scenario, PaperScenariosMatchThePaper) {
  struct Expect {
    std::string name;
    Vec3 bbox_mm;
    double stroke_mm;
    int sweeps;
    std::vector<int> per_axis;
  };
  for (const Expect& e : {Expect{"bracket", Vec3(35, 30, 35), 20, 1246, {151, 201, 251, 241, 221, 181}},
                          Expect{"heatshield", Vec3(30, 30, 100), 70, 1526, {501, 301, 301, 121, 161, 141}}}) {
    SCOPED_TRACE(e.name);
    const Scenario s = load_scenario(test::scenario(e.name));
    const TriMesh m = load_solid(s.object.mesh, "object");
    const Vec3 size = bounding_box(m).size() * 1e3;
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(size[a], e.bbox_mm[a], 0.5);
    EXPECT_NEAR(s.object.mass_kg * 1e3, 50, 1e-9);
    EXPECT_NEAR(s.gripper.stroke_m * 1e3, e.stroke_mm, 1e-9);
    EXPECT_DOUBLE_EQ(s.gripper.force_N, 50);
    EXPECT_DOUBLE_EQ(s.material.mu_finger_object, 0.4);
    EXPECT_EQ(s.sweep_grasp_count(), e.sweeps);
    ASSERT_EQ(s.sweeps.size(), e.per_axis.size());
    for (std::size_t i = 0; i < e.per_axis.size(); ++i) EXPECT_EQ(s.sweeps[i].samples(), e.per_axis[i]);
    EXPECT_DOUBLE_EQ(s.quality.weights.at("S"), 1);
    EXPECT_DOUBLE_EQ(s.quality.weights.at("A"), 1);
    EXPECT_DOUBLE_EQ(s.quality.weights.at("W"), 0.1);
    EXPECT_DOUBLE_EQ(s.quality.weights.at("T"), 0.01);
    EXPECT_DOUBLE_EQ(s.quality.weights.at("V"), 0.01);
    EXPECT_DOUBLE_EQ(s.quality.weights.at("C"), 0);
    EXPECT_DOUBLE_EQ(s.quality.weights.at("R"), 0);
    ASSERT_TRUE(s.fingers.sections.count("pfo"));  // read by the pfo-openscad plugin
    EXPECT_TRUE(analyze_topology(m).closed());
    EXPECT_TRUE(analyze_topology(m).consistently_oriented());
  }
}

TEST(Scenario, BracketPfoStartValuesAreTable2) {
  const Scenario s = load_scenario(test::scenario("bracket"));
  std::map<std::string, double> start;
  for (const auto& p : load_finger_method(Registry::global(), s, "pfo").params) start[p.name] = p.start;
  EXPECT_EQ(start, (std::map<std::string, double>{{"diameter", 10}, {"width", 10}, {"cutwidth", 5}, {"cutdepth", 5}, {"cutangle", 45}}));
  EXPECT_EQ(s.fingers.left.kind, FingerShape::Kind::Round);
  EXPECT_EQ(s.fingers.right.kind, FingerShape::Kind::Block);
}

TEST(Scenario, HeatshieldPfoStartValuesAreTable3) {
  const Scenario s = load_scenario(test::scenario("heatshield"));
  std::map<std::string, double> start;
  std::map<std::string, bool> fixed;
  for (const auto& p : load_finger_method(Registry::global(), s, "pfo").params) {
    start[p.name] = p.start;
    fixed[p.name] = p.fixed;
  }
  EXPECT_EQ(start, (std::map<std::string, double>{{"angle", 20}, {"width", 30}, {"dist_x", 13}, {"dist_y", 13}, {"radius", 5},
                                                 {"height", 5}, {"cutdepth", 15}, {"cutwidth", 30}}));
  EXPECT_TRUE(fixed["cutdepth"]);
  EXPECT_TRUE(fixed["cutwidth"]);
  EXPECT_FALSE(fixed["angle"]);
}

TEST(Scenario, UnknownKeyNamesLineAndAllowedKeys) {
  expect_error("mass_g: 50", "mass_kg: 0.05", {"scenario.yaml:", "object.mass_kg", "unknown key", "mass_g"});
}
TEST(Scenario, ObjectiveIsThePapersQOrTheAlignedShare) {
  EXPECT_EQ(load_scenario(test::scenario("cube")).quality.objective, "paper");  // the default
  expect_error("quality:\n", "quality:\n  objective: best\n", {"quality.objective", "paper", "aligned"});
}
TEST(Scenario, MissingRequiredKey) { expect_error("  mass_g: 50\n", "", {"object.mass_g", "required"}); }
TEST(Scenario, NegativeMass) { expect_error("mass_g: 50", "mass_g: -5", {"object.mass_g", "out of range"}); }
TEST(Scenario, WrongType) { expect_error("mass_g: 50", "mass_g: heavy", {"object.mass_g", "not a number"}); }
TEST(Scenario, NegativeFriction) {
  expect_error("friction_finger_object: 0.4", "friction_finger_object: -0.1", {"material.friction_finger_object", "out of range"});
}
TEST(Scenario, ZeroStroke) { expect_error("stroke_mm: 40", "stroke_mm: 0", {"gripper.stroke_mm", "out of range"}); }
TEST(Scenario, SweepStepNotPositive) {
  expect_error("x_mm: {min: -4, step: 2, max: 4}", "x_mm: {min: -4, step: 0, max: 4}", {"experiments.sweeps.x_mm.step", "> 0"});
}
TEST(Scenario, SweepMinAboveMax) {
  expect_error("x_mm: {min: -4, step: 2, max: 4}", "x_mm: {min: 5, step: 2, max: 4}", {"experiments.sweeps.x_mm.min"});
}
TEST(Scenario, BadPoseLength) {
  expect_error("xyz_mm: [0, 0, 20]", "xyz_mm: [0, 20]", {"grasp.nominal.xyz_mm", "3 numbers"});
}
TEST(Scenario, MissingMeshFile) { expect_error("mesh: cube.scad", "mesh: nope.stl", {"object.mesh", "does not exist"}); }
// A name the file system refuses to look up (a component longer than NAME_MAX, 255 bytes on
// Linux) is an input error naming the field and the system's reason, not an escaping
// std::filesystem_error (found by the scenario fuzzer, 2026-12-23)
TEST(Scenario, MeshNameTooLongForTheFileSystem) {
  expect_error("mesh: cube.scad", "mesh: " + std::string(300, 'a') + ".stl", {"object.mesh", "cannot be looked up", "File name too long"});
}
TEST(Scenario, WrongMeshExtension) { expect_error("mesh: cube.scad", "mesh: cube.step", {"object.mesh", "extension"}); }
TEST(Scenario, BadChoice) {
  expect_error("angle_deg: 8}", "angle_deg: 8, distribution: cauchy}", {"distribution", "uniform, gaussian"});
}
TEST(Scenario, LineAndColumnAreRight) {
  // mass_g sits on line 7 of the cube scenario (1-based) in column 3
  const auto file = test::scenario("cube");
  std::string text = read(file);
  text.replace(text.find("mass_g: 50"), 10, "mass_g: -1");
  try {
    parse_scenario(text, file);
    FAIL();
  } catch (const InputError& e) {
    std::istringstream lines(read(file));
    std::string line;
    int n = 0, found = 0;
    while (std::getline(lines, line)) {
      ++n;
      if (line.find("mass_g: 50") != std::string::npos) found = n;
    }
    const std::string where = file.string() + ":" + std::to_string(found) + ":";
    EXPECT_NE(std::string(e.what()).find(where), std::string::npos) << e.what() << " vs " << where;
  }
}
TEST(Scenario, InvalidYaml) {
  try {
    parse_scenario("name: [unclosed\n", "x.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("x.yaml:"), std::string::npos);
  }
}
TEST(Scenario, UrdfGivesStrokeAndForce) {
  const auto file = test::scenario("cube");
  std::string text = read(file);
  text.replace(text.find("  stroke_mm: 40"), 15, "  ");
  text.replace(text.find("  force_n: 50"), 13, "  ");
  const Scenario s = parse_scenario(text, file);
  EXPECT_NEAR(s.gripper.stroke_m, 0.02, 1e-12);  // two joints of 10 mm in the default URDF
  EXPECT_DOUBLE_EQ(s.gripper.force_N, 50);
  EXPECT_EQ(s.gripper.base_link, "base");
  EXPECT_EQ(s.gripper.left_joint, "finger_left_joint");
}
TEST(Scenario, BadUrdfRefused) {
  test::TempDir dir;
  test::write_text(dir / "g.urdf", "<robot name='x'><link name='a'/></robot>");
  const auto file = test::scenario("cube");
  std::string text = read(file);
  text.replace(text.find("../common/parallel_gripper.urdf"), 31, (dir / "g.urdf").string());
  try {
    parse_scenario(text, file);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("prismatic"), std::string::npos) << e.what();
  }
}

TEST(Scenario, GripperPresetBoundsStrokeAndForce) {
  // the cube's 40 mm stroke and 50 N fit the custom preset (60 mm, 10-100 N); more do not
  const std::string preset = "  preset: ../grippers/custom.yaml\n  stroke_mm: ";
  {
    const auto file = test::scenario("cube");
    std::string text = read(file);
    text.replace(text.find("  stroke_mm: "), 13, preset);
    const Scenario s = parse_scenario(text, file);
    ASSERT_TRUE(s.gripper.preset);
    EXPECT_EQ(s.gripper.preset->name, "custom");
    ASSERT_TRUE(s.gripper.preset->mount);
  }
  expect_error("  stroke_mm: 40", preset + "70", {"cube/scenario.yaml:", "gripper.stroke_mm", "more than the stroke of custom"});
  expect_error("  force_n: 50", "  preset: ../grippers/custom.yaml\n  force_n: 150", {"gripper.force_n", "outside the grip force range"});
  expect_error("  force_n: 50", "  preset: ../grippers/none.yaml\n  force_n: 50", {"gripper.preset", "does not exist"});
}

// Found by tests/fuzz/run (fuzz_scenario): a YAML complex key ("? key") or a list as a key
// made yaml-cpp throw a conversion error past the parser's own checks.
TEST(Scenario, NonScalarKeysAreRefusedWithTheirLocation) {
  expect_error("fingers:\n  base:\n", "fingers:\n  base:\n    ? [left]\n    : 1\n", {"a key must be a plain name"});
  expect_error("name: cube", "[name]: cube", {"a key must be a plain name"});
  EXPECT_THROW(parse_scenario("- a\n- b\n", "list.yaml"), InputError);
  EXPECT_THROW(parse_scenario("just text", "scalar.yaml"), InputError);
}

// Found by tests/fuzz/run (fuzz_urdf): invalid UTF-8 in a URDF made TinyXML (inside urdfdom)
// read past its buffer. Such files are refused before parsing.
TEST(Scenario, UrdfWithInvalidUtf8IsRefused) {
  test::TempDir dir;
  std::string urdf = read(test::source_dir() / "scenarios/common/parallel_gripper.urdf");
  urdf.replace(urdf.find("<link ") + 6, 0, std::string(20, '\xff'));
  test::write_text(dir / "g.urdf", urdf);
  std::string text = read(test::scenario("cube"));
  text.replace(text.find("../common/parallel_gripper.urdf"), 31, (dir / "g.urdf").string());
  test::write_text(dir / "cube.scad", read(test::source_dir() / "scenarios/cube/cube.scad"));
  test::write_text(dir / "plate.scad", read(test::source_dir() / "scenarios/common/plate.scad"));
  text.replace(text.find("../common/plate.scad"), 20, (dir / "plate.scad").string());
  try {
    parse_scenario(text, dir / "scenario.yaml");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not valid UTF-8"), std::string::npos) << e.what();
  }
}

namespace {
// The cube scenario with an alignment section added after its name line.
std::string with_alignment(const std::string& section) {
  std::string text = read(test::scenario("cube"));
  const auto at = text.find("name: cube\n");
  text.insert(at + std::string("name: cube\n").size(), "alignment: " + section + "\n");
  return text;
}
}  // namespace

TEST(Scenario, AlignmentFreeAxesAndWeights) {
  Scenario s = parse_scenario(with_alignment("{free: [y, thy], weights: code}"), test::scenario("cube"));
  EXPECT_EQ(s.alignment.free.text(), "y thy");
  EXPECT_EQ(s.alignment.weights, "code");
  EXPECT_DOUBLE_EQ(alignment_criterion(s.alignment).w_ang, 1.0);
  s = load_scenario(test::scenario("cube"));
  EXPECT_FALSE(s.alignment.free.any());  // default: the strict test
  EXPECT_EQ(s.alignment.weights, "paper");
  // d_lin is measured at the grasp point: the object's point at the nominal TCP
  EXPECT_EQ(s.alignment.reference, "grasp_point");
  EXPECT_TRUE(s.alignment.p_OR.isApprox(s.X_OT_nominal.translation()));
  s = parse_scenario(with_alignment("{reference: origin}"), test::scenario("cube"));
  EXPECT_TRUE(s.alignment.p_OR.isZero());
  // the paper's scenarios declare theirs (scenarios/README.md says why)
  EXPECT_EQ(load_scenario(test::scenario("bracket")).alignment.free.text(), "z");
  EXPECT_EQ(load_scenario(test::scenario("heatshield")).alignment.free.text(), "y");
}

TEST(Scenario, AlignmentFreeAxesMistakes) {
  const auto file = test::scenario("cube");
  auto refused = [&](const std::string& section, const std::vector<std::string>& needles) {
    try {
      parse_scenario(with_alignment(section), file);
      ADD_FAILURE() << "accepted: " << section;
    } catch (const InputError& e) {
      for (const auto& n : needles) EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what() << "\nmissing: " << n;
    }
  };
  refused("{free: [y, q]}", {"scenario.yaml:3:23", "alignment.free", "'q' is not a TCP-frame axis", "x y z thx thy thz"});
  refused("{free: [z, z]}", {"alignment.free", "'z' is listed twice"});
  refused("{free: z}", {"alignment.free", "a list of TCP-frame axes"});
  refused("{weights: code, w_ang: 1}", {"alignment.weights", "remove w_lin and w_ang"});
  refused("{weights: paperish}", {"alignment.weights"});
}
