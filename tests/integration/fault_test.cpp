// Fault injection: engines that return NaN, throw, or never come to rest turn every grasp into
// `failure: simulation` with the reason, the run continues and the report counts them;
// outputs to a full or read-only disk fail with a clear error and leave nothing half-written.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/mount.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "fingerforge/evaluation.hpp"
#include "fingerforge/registry.hpp"
#include "test_support.hpp"

using namespace ff;

namespace {

struct ShellRun {
  int code;
  std::string out, err;
};
ShellRun sh(const std::string& cmd) {
  test::TempDir dir;
  ShellRun r{};
  FILE* p = popen((cmd + " 2>" + (dir / "err").string()).c_str(), "r");
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  FILE* e = fopen((dir / "err").c_str(), "r");
  while (e && (n = fread(buf.data(), 1, buf.size(), e)) > 0) r.err.append(buf.data(), n);
  if (e) fclose(e);
  return r;
}
const std::string ff_bin = std::string(FF_BINARY_DIR) + "/fingerforge";

class FaultEngine : public ::testing::TestWithParam<std::pair<std::string, std::string>> {};

}  // namespace

TEST_P(FaultEngine, EveryGraspIsASimulationFailureAndTheBatchCompletes) {
  const auto& [name, expected_reason] = GetParam();
  Registry reg;
  reg.scan({FF_FAULT_PLUGIN_DIR});
  auto engine = reg.create<Engine>(name);
  const Scenario s = load_scenario(test::scenario("cube"));
  const auto model = std::make_shared<const GraspModel>(compile_model(s, base_fingers(s)));
  const GraspSimulator sim(*engine, model, {});
  const EvaluationSets sets = evaluation_sets(s, 3);
  const Evaluation e = evaluate_design(sim, sets, 2);
  ASSERT_EQ(e.evaluation.size(), sets.evaluation.size());
  for (const GraspRecord& r : e.evaluation) {
    EXPECT_EQ(r.outcome, Outcome::Failure);
    EXPECT_EQ(r.reason_class(), "simulation") << r.reason;
    EXPECT_NE(r.reason.find(expected_reason), std::string::npos) << r.reason;
  }
  EXPECT_EQ(e.quality.evaluation.simulation, static_cast<int>(sets.evaluation.size()));
  EXPECT_EQ(e.quality.index.at("S"), 0.0);
  EXPECT_FALSE(e.quality.warnings.empty());  // more than 5 % simulation failures, said loudly
}

INSTANTIATE_TEST_SUITE_P(Faults, FaultEngine,
                         ::testing::Values(std::make_pair("fault-nan", "NaN"), std::make_pair("fault-throw", "injected engine fault"),
                                           std::make_pair("fault-restless", "time-out")));

TEST(FaultCli, EvaluateWithAFailingEngineReportsTheFailures) {
  const ShellRun r = sh("FINGERFORGE_PLUGIN_PATH=" + std::string(FF_FAULT_PLUGIN_DIR) + " " + ff_bin + " evaluate " +
                   test::scenario("cube").string() + " --engine fault-throw --grasps 6 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["evaluation"]["simulation_failures"], 6);
  EXPECT_EQ(j["evaluation"]["by_reason"]["failure: simulation"], 6);
  EXPECT_FALSE(j["warnings"].empty());
}

// An engine that lacks a feature the grasp protocol needs is refused by the feature's name
// before anything is simulated, by a single-engine command and by compare.
TEST(FaultCli, EngineWithoutTheProtocolsFeaturesIsRefusedNamingTheFeature) {
  const std::string path = "FINGERFORGE_PLUGIN_PATH=" + std::string(FF_FAULT_PLUGIN_DIR) + " ";
  const ShellRun r = sh(path + ff_bin + " evaluate " + test::scenario("cube").string() + " --engine fault-featureless --grasps 2");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("does not have the feature 'kinematic-base', which the grasp protocol needs"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("it has: fault-injection"), std::string::npos) << r.err;
  test::TempDir dir;
  const ShellRun c = sh(path + ff_bin + " compare " + test::scenario("cube").string() +
                        " --engines ode,fault-featureless --every 40 -o " + dir.path().string());
  EXPECT_EQ(c.code, 2) << c.err;
  EXPECT_NE(c.err.find("'kinematic-base'"), std::string::npos) << c.err;
  // the same stand-in with the features runs (and fails its grasps as it is meant to)
  EXPECT_EQ(sh(path + ff_bin + " evaluate " + test::scenario("cube").string() + " --engine fault-throw --grasps 2").code, 0);
}

TEST(FaultCli, FailingOpenscadScriptIsAnErrorNamingTheScript) {
  test::TempDir dir;
  std::string yaml;
  {
    std::ifstream in(test::scenario("bracket"));
    yaml.assign(std::istreambuf_iterator<char>(in), {});
  }
  const auto src = test::source_dir() / "scenarios" / "bracket";
  for (const char* f : {"bracket.scad", "fixture.scad"}) std::filesystem::copy_file(src / f, dir / f);
  std::filesystem::create_directories(dir / ".." / "common");
  yaml.replace(yaml.find("../common/parallel_gripper.urdf"), 31, (test::source_dir() / "scenarios/common/parallel_gripper.urdf").string());
  test::write_text(dir / "pfo.scad", "assert(cutdepth < 3, \"cut too deep for this test\"); cube(10);\n");
  test::write_text(dir / "scenario.yaml", yaml);
  const ShellRun r = sh(ff_bin + " fingers " + (dir / "scenario.yaml").string() + " --method pfo -o " + (dir / "out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("pfo.scad"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cut too deep"), std::string::npos) << r.err;  // openscad's own message
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "left.stl"));
}

TEST(FaultCli, ReadOnlyOutputFolderIsAClearErrorWithNothingWritten) {
  // sysfs refuses new files even to root
  const ShellRun r = sh(ff_bin + " fingers " + test::scenario("cube").string() + " --method ifm -o /sys/ff-output");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("/sys/ff-output"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists("/sys/ff-output"));
}

TEST(FaultCli, FullDiskLeavesNoTruncatedFile) {
  test::TempDir dir;
  const auto mnt = dir / "full";
  std::filesystem::create_directories(mnt);
  if (::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=64k") != 0)
    GTEST_SKIP() << "cannot mount a small tmpfs here (needs root with CAP_SYS_ADMIN); the read-only case still runs";
  // IFM fingers of the cube are ~0.8 MB of STL each: the first file does not fit
  const ShellRun r = sh(ff_bin + " fingers " + test::scenario("cube").string() + " --method ifm -o " + (mnt / "out").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("left.stl"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("No space left"), std::string::npos) << r.err;
  std::size_t files = 0;
  for (const auto& f : std::filesystem::recursive_directory_iterator(mnt))
    if (f.is_regular_file()) ++files;
  EXPECT_EQ(files, 0u) << "a partial output was left behind";
  ::umount(mnt.c_str());
}
