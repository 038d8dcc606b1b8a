// The fingerforge program end to end: exit codes, messages and JSON of each command.
#include <gtest/gtest.h>

#include "fingerforge/sdk/engine.hpp"
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>

#include <signal.h>
#include <unistd.h>

#include "test_support.hpp"

namespace {

using CliRun = ff::test::ShellRun;

// Runs the built program with arguments.
CliRun run(const std::string& args) { return ff::test::run_shell(std::string(FF_BINARY_DIR) + "/fingerforge " + args); }

std::string scen(const std::string& name) { return ff::test::scenario(name).string(); }

}  // namespace

TEST(Cli, HelpForEveryCommand) {
  for (const char* c : {"", "plugins", "mesh", "validate", "simulate", "fingers", "scene", "evaluate", "align", "design", "compare", "report"}) {
    const CliRun r = run(std::string(c) + " --help");
    EXPECT_EQ(r.code, 0) << c;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << c;
  }
}

TEST(Cli, UnknownCommandIsUsageError) { EXPECT_EQ(run("frobnicate").code, 2); }

TEST(Cli, PluginsListsOdeWithCapabilities) {
  const CliRun r = run("plugins --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  bool found = false;
  for (const auto& p : j["plugins"])
    if (p["kind"] == "engine" && p["name"] == "ode") {
      found = true;
      EXPECT_FALSE(p["capabilities"].empty());
      EXPECT_FALSE(p["path"].template get<std::string>().empty());
      EXPECT_EQ(p["interface_version"], FF_SDK_ENGINE_VERSION);
      EXPECT_EQ(p["default_settings"]["surface_layer_mm"], "0.05") << p.dump();  // its settings table
    }
  // the method names of scenarios are the generators' own aliases
  bool ifm = false;
  for (const auto& p : j["plugins"])
    if (p["kind"] == "fingers" && p["name"] == "ifm-imprint") ifm = p["aliases"] == nlohmann::json::array({"ifm"});
  EXPECT_TRUE(ifm) << r.out;
  EXPECT_TRUE(found) << r.out;
}

TEST(Cli, PluginsReportsRefusalsFromPluginPath) {
  const CliRun r = run("plugins --json");
  ASSERT_EQ(r.code, 0);
  const std::string cmd = std::string("env FINGERFORGE_PLUGIN_PATH=") + FF_TEST_PLUGIN_DIR + " ";
  ff::test::TempDir dir;
  FILE* p = popen((cmd + FF_BINARY_DIR + "/fingerforge plugins --json").c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  EXPECT_EQ(pclose(p), 0);
  const auto j = nlohmann::json::parse(out);
  EXPECT_GE(j["refused"].size(), 3u);
  bool version = false;
  for (const auto& x : j["refused"])
    if (x["reason"].get<std::string>().find("999") != std::string::npos) version = true;
  EXPECT_TRUE(version) << out;
}

TEST(Cli, MeshJsonOfAScenarioStl) {
  const CliRun r = run("mesh --json " + (ff::test::source_dir() / "scenarios/stlbox/lblock.stl").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["triangles"], 20);
  EXPECT_NEAR(j["volume_mm3"].get<double>(), 9000, 1e-6);
  EXPECT_EQ(j["closed"], true);
  EXPECT_EQ(j["open_edges"], 0);
  EXPECT_NEAR(j["bbox_max_mm"][0].get<double>(), 30, 1e-6);
}

TEST(Cli, MeshRefusesBrokenFileWithExit2) {
  ff::test::TempDir dir;
  ff::test::write_text(dir / "broken.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 1 2\n");
  const CliRun r = run("mesh " + (dir / "broken.stl").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("broken.stl"), std::string::npos) << r.err;
}

TEST(Cli, MeshSolidRefusesOpenMesh) {
  ff::test::TempDir dir;
  ff::test::write_text(dir / "open.stl",
                       "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid x\n");
  EXPECT_EQ(run("mesh " + (dir / "open.stl").string()).code, 0);
  const CliRun r = run("mesh --solid " + (dir / "open.stl").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("3 open edges"), std::string::npos) << r.err;
}

TEST(Cli, ValidateBracketPrintsPaperFigures) {
  const CliRun r = run("validate --json " + scen("bracket"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto size = j["object"]["bbox_size_mm"];
  EXPECT_NEAR(size[0].get<double>(), 35, 0.5);
  EXPECT_NEAR(size[1].get<double>(), 30, 0.5);
  EXPECT_NEAR(size[2].get<double>(), 35, 0.5);
  EXPECT_EQ(j["object"]["mass_g"], 50.0);
  EXPECT_EQ(j["gripper"]["stroke_mm"], 20.0);
  EXPECT_EQ(j["gripper"]["force_n"], 50.0);
  EXPECT_EQ(j["experiments"]["sweep_grasps"], 1246);
  EXPECT_EQ(j["experiments"]["sweeps"]["z"]["grasps"], 251);
  // the contact geometry of every solid, with its memory (docs/engines.md)
  const auto& cg = j["contact_geometry"];
  EXPECT_EQ(cg["voxel_mm"], 0.2);
  ASSERT_EQ(cg["solids"].size(), 5u);
  double sum = 0;
  for (const auto& solid : cg["solids"]) {
    EXPECT_GT(solid["samples"].get<int>(), 100) << solid;
    EXPECT_GT(solid["active_voxels"].get<long>(), 1000) << solid;
    EXPECT_GT(solid["memory_mib"].get<double>(), 0.1) << solid;
    sum += solid["memory_mib"].get<double>();
  }
  EXPECT_NEAR(cg["memory_mib"].get<double>(), sum, 1e-9);
  EXPECT_EQ(cg["solids"][0]["solid"], "object");
}

TEST(Cli, ValidateTextForHeatshield) {
  const CliRun r = run("validate " + scen("heatshield"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("30.00 x 30.00 x 100.00 mm"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1526 sweep grasps"), std::string::npos) << r.out;
}

// A scenario without an `engine:` section runs on the documented default (ode): the peg and
// the stlbox scenarios ship without one.
TEST(Cli, AScenarioWithoutAnEngineSectionRunsOnTheDefaultEngine) {
  for (const char* name : {"peg", "stlbox"}) {
    const CliRun v = run("validate --json " + scen(name));
    ASSERT_EQ(v.code, 0) << name << ": " << v.err;
    EXPECT_EQ(nlohmann::json::parse(v.out)["engine"]["name"], "ode") << name;
  }
  const CliRun s = run("simulate --json " + scen("peg"));
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_EQ(nlohmann::json::parse(s.out)["engine"], "ode");
}

TEST(Cli, ValidateRefusesTypoWithLocation) {
  ff::test::TempDir dir;
  std::FILE* in = std::fopen(scen("cube").c_str(), "r");
  std::string text;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), in)) > 0) text.append(buf.data(), n);
  std::fclose(in);
  text.replace(text.find("mass_g"), 6, "mass_kg");
  const auto file = ff::test::source_dir() / "scenarios/cube/typo-test.yaml";
  ff::test::write_text(file, text);
  const CliRun r = run("validate " + file.string());
  std::filesystem::remove(file);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("typo-test.yaml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("object.mass_kg"), std::string::npos) << r.err;
}

TEST(Cli, SimulateNominalCubeSucceeds) {
  const CliRun r = run("simulate --json " + scen("cube"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["outcome"], "success");
  EXPECT_TRUE(j.contains("pose_error_mm"));
  EXPECT_TRUE(j.contains("pose_error_deg"));
  EXPECT_TRUE(j.contains("wall_ms"));
}

TEST(Cli, SimulateBracketOffsetDownIsCollision) {
  const CliRun r = run("simulate --json --offset z=12 " + scen("bracket"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["outcome"], "failure");
  EXPECT_EQ(j["reason"].get<std::string>().substr(0, 9), "collision");
}

// A grasp that fails before its 10th step still has a trajectory: the placed world (frame 0),
// which the report shows for collisions at placement.
TEST(Cli, RecordOfAGraspThatFailsAtOnceStartsWithThePlacedWorld) {
  ff::test::TempDir dir;
  const CliRun r = run("simulate --json --offset z=30 --record " + (dir / "traj.json").string() + " " + scen("cube"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["outcome"], "failure");
  std::ifstream in(dir / "traj.json");
  const auto j = nlohmann::json::parse(std::string(std::istreambuf_iterator<char>(in), {}));
  ASSERT_GE(j["frames"].size(), 1u);
  EXPECT_EQ(j["frames"][0]["phase"], "place");
  EXPECT_EQ(j["frames"][0]["t_s"], 0.0);
  EXPECT_EQ(j["frames"][0]["X_WB"].size(), 5u);
}

TEST(Cli, SimulateRecordsTrajectory) {
  ff::test::TempDir dir;
  const CliRun r = run("simulate --record " + (dir / "traj.json").string() + " " + scen("cube"));
  ASSERT_EQ(r.code, 0) << r.err;
  std::FILE* f = std::fopen((dir / "traj.json").c_str(), "r");
  ASSERT_NE(f, nullptr);
  std::string text;
  std::array<char, 65536> buf{};
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), f)) > 0) text.append(buf.data(), n);
  std::fclose(f);
  const auto j = nlohmann::json::parse(text);
  EXPECT_EQ(j["format"], "fingerforge-trajectory");
  EXPECT_EQ(j["version"], 2);
  EXPECT_GT(j["frames"].size(), 50u);
  EXPECT_EQ(j["frames"][0]["X_WB"].size(), 5u);
  EXPECT_EQ(j["frames"][0]["X_WB"][1].size(), 7u);  // x y z (mm), qw qx qy qz
  EXPECT_EQ(j["record"]["outcome"], "success");
}

TEST(Cli, SimulateBadOffsetAndUnknownEngine) {
  EXPECT_EQ(run("simulate --offset q=3 " + scen("cube")).code, 2);
  const CliRun r = run("simulate --engine warp " + scen("cube"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("ode"), std::string::npos) << r.err;  // lists the known engines
  const CliRun s = run("simulate --engine-set bogus=1 " + scen("cube"));
  EXPECT_EQ(s.code, 2);
  EXPECT_NE(s.err.find("bogus"), std::string::npos) << s.err;
}

TEST(Cli, FingersWritesPrintableStlAndJsonForEveryMethod) {
  const std::map<std::string, std::string> plugin{{"pfo", "pfo-openscad"}, {"ifm", "ifm-imprint"}, {"pfo-ifm", "pfo-ifm"}};
  for (const auto& [method, plugin_name] : plugin) {
    ff::test::TempDir dir;
    const CliRun r = run("fingers " + scen("bracket") + " --method " + method + " -o " + dir.path().string() + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["method"], plugin_name);
    for (const char* side : {"left", "right"}) {
      const auto& f = j["fingers"][side];
      EXPECT_TRUE(f["closed"].get<bool>());
      EXPECT_EQ(f["self_intersections"], 0);
      EXPECT_GT(f["volume_mm3"].get<double>(), 1000);
      EXPECT_GE(f["min_wall_mm"].get<double>(), 1.0);
      const auto stl = dir / (std::string(side) + ".stl");
      ASSERT_TRUE(std::filesystem::exists(stl));
      // the project's own reader and checker
      const CliRun m = run("mesh " + stl.string() + " --solid --json");
      EXPECT_EQ(m.code, 0) << m.err;
      // an independent STL checker, where installed
      if (std::system("command -v admesh >/dev/null 2>&1") == 0) {
        const std::string cmd = "admesh " + stl.string() + " 2>&1";
        FILE* p = popen(cmd.c_str(), "r");
        std::string out;
        std::array<char, 4096> buf{};
        std::size_t n;
        while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
        pclose(p);
        auto field = [&](const std::string& key) {
          const auto at = out.find(key);
          return at == std::string::npos ? -1 : std::atoi(out.c_str() + out.find(':', at) + 1);
        };
        EXPECT_EQ(field("Number of parts"), 1) << out;
        EXPECT_EQ(field("Degenerate facets"), 0) << out;
        EXPECT_EQ(field("Edges fixed"), 0) << out;
        EXPECT_EQ(field("Facets removed"), 0) << out;
        EXPECT_EQ(field("Backwards edges"), 0) << out;
        EXPECT_EQ(field("Normals fixed"), 0) << out;
      }
    }
    EXPECT_TRUE(std::filesystem::exists(dir / "fingers.json"));
  }
}

TEST(Cli, FingersRefusesBadParametersWithoutWritingAnything) {
  ff::test::TempDir dir;
  const auto out = dir / "out";
  CliRun r = run("fingers " + scen("bracket") + " --method ifm --param depth=7 -o " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("outside its bounds"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out / "left.stl"));
  r = run("fingers " + scen("bracket") + " --method ifm --param detph=1 -o " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("depth [mm]"), std::string::npos) << r.err;
  r = run("fingers " + scen("bracket") + " --method nosuch -o " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("ifm-imprint"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out / "left.stl"));
}

TEST(Cli, SimulateWithGeneratedFingers) {
  for (const char* method : {"pfo", "ifm"}) {
    const CliRun r = run("simulate " + scen("bracket") + " --method " + method + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["outcome"], "success") << method;
  }
}

TEST(Cli, SceneWritesTheNominalGraspAsStlAndPicture) {
  ff::test::TempDir dir;
  const bool can_render = std::system("command -v xvfb-run >/dev/null 2>&1 && command -v openscad >/dev/null 2>&1") == 0;
  const CliRun r = run("scene " + scen("cube") + " -o " + (dir / "scene").string() +
                       (can_render ? " --png " + (dir / "cube.png").string() : ""));
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"object.stl", "fixture.stl", "left.stl", "right.stl", "gripper.stl", "scene.scad"})
    EXPECT_TRUE(std::filesystem::exists(dir / "scene" / f)) << f;
  if (can_render) {
    EXPECT_GT(std::filesystem::file_size(dir / "cube.png"), 1000u);
  }
}

namespace {
std::string read(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}
int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

// align on a scenario: rows, per-axis rates summing to 100 %, an SVG that renders, and the
// same CSV for 1 and 2 threads.
void check_align(const std::string& scenario, const std::string& extra, int expected_rows) {
  ff::test::TempDir dir;
  const auto a = dir / "a", b = dir / "b";
  CliRun r = run("align " + scen(scenario) + " " + extra + " --threads 1 -o " + a.string());
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("align " + scen(scenario) + " " + extra + " --threads 2 -o " + b.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = read(a / "grasps.csv");
  EXPECT_EQ(lines(csv), expected_rows + 1);  // header
  EXPECT_EQ(csv, read(b / "grasps.csv"));
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["grasps"], expected_rows);
  for (const auto& [axis, rates] : j["per_axis"].items())
    EXPECT_NEAR(rates["success_pct"].get<double>() + rates["misaligned_pct"].get<double>() + rates["failure_pct"].get<double>(),
                100.0, 1e-9)
        << axis;
  const std::string svg = read(a / "alignment.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  if (std::system("command -v rsvg-convert >/dev/null 2>&1") == 0) {
    EXPECT_TRUE(std::filesystem::exists(a / "alignment.png"));
  }
  EXPECT_NE(read(a / "table.md").find("| total |"), std::string::npos);
  // the readings (alignment_criterion.hpp): strict and code always, the free axes when the
  // scenario has some; the outcome is the free-axes reading's, which is never below strict
  const std::string free = j["alignment"]["free"];
  for (const auto& [axis, rates] : j["per_axis"].items()) {
    const auto& rd = rates["readings"];
    ASSERT_TRUE(rd.contains("strict") && rd.contains("code")) << axis;
    EXPECT_EQ(rd.contains("free"), free != "none") << axis;
    const auto& scenario_reading = free != "none" ? rd["free"] : rd["strict"];
    EXPECT_EQ(scenario_reading["success_pct"], rates["success_pct"]) << axis;
    EXPECT_GE(scenario_reading["success_pct"].get<double>(), rd["strict"]["success_pct"].get<double>()) << axis;
    for (const char* k : {"strict", "code"}) EXPECT_EQ(rd[k]["failure_pct"], rates["failure_pct"]) << axis << ' ' << k;
  }
  if (free != "none") {
    EXPECT_NE(read(a / "table.md").find("free axes (" + free + "): S / M %"), std::string::npos);
  }
}
}  // namespace

TEST(Cli, AlignCubeSweepsAreThreadIndependent) { check_align("cube", "--method ifm", 10); }
TEST(Cli, AlignBracketEveryFortiethSample) { check_align("bracket", "--method pfo --every 40", 35); }
TEST(Cli, AlignRefusesUnknownAxis) {
  const CliRun r = run("align " + scen("cube") + " --axes x,q -o /tmp/ff-never-written");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no sweep along 'q'"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists("/tmp/ff-never-written"));
}
// The paper's full sweeps with the PFO start values: 1246 and 1526 grasps (minutes: slow).
TEST(CliSlow, AlignBracketFullSweeps) { check_align("bracket", "--method pfo", 1246); }
TEST(CliSlow, AlignHeatshieldFullSweeps) { check_align("heatshield", "--method pfo", 1526); }

namespace {
nlohmann::json without_timings(const std::filesystem::path& design_json) {
  nlohmann::json j = nlohmann::json::parse(read(design_json));
  j.erase("timings");
  return j;
}
int journal_lines(const std::filesystem::path& dir) {
  return std::filesystem::exists(dir / "journal.jsonl") ? lines(read(dir / "journal.jsonl")) : 0;
}
}  // namespace

// From a deliberately loose start (large clearance, no depth) the simplex finds a better cube design.
TEST(Cli, DesignCubeImprovesOverItsStart) {
  ff::test::TempDir dir;
  const CliRun r = run("design " + scen("cube") +
                       " --method ifm --param clearance=2 --param funnel_width=5 --param funnel_angle=10 --budget 10 --no-align -o " + dir.path().string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = without_timings(dir / "design.json");
  EXPECT_GT(j["q_best"].get<double>(), j["q_start"].get<double>()) << j.dump(2);
  EXPECT_EQ(j["evaluations"], 10);
  EXPECT_EQ(journal_lines(dir.path()), 10);
  for (const char* f : {"left.stl", "right.stl", "fingers.json", "convergence.svg", "run.json"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  EXPECT_EQ(run("mesh " + (dir / "left.stl").string() + " --solid").code, 0);
}

// kill -9 in the middle of a design run, then --resume: the same design.json (timings aside)
// as an uninterrupted run with the same seed, without repeating the journaled evaluations.
TEST(Cli, DesignKilledAndResumedEndsLikeAnUninterruptedRun) {
  ff::test::TempDir dir;
  const std::string args = "design " + scen("cube") + " --method ifm --budget 8 --grasps 10 --align-every 5 ";
  const auto whole = dir / "whole", killed = dir / "killed";
  ASSERT_EQ(run(args + "-o " + whole.string()).code, 0);

  const std::string cmd = std::string(FF_BINARY_DIR) + "/fingerforge " + args + "-o " + killed.string() + " >/dev/null 2>&1 & echo $!";
  FILE* p = popen(cmd.c_str(), "r");
  int pid = 0;
  ASSERT_EQ(fscanf(p, "%d", &pid), 1);
  pclose(p);
  // Poll until three evaluations are journaled, however long a loaded machine takes (this is
  // not a timing test: CI under ctest -j2 took > 30 s for one evaluation); 10 min at most.
  for (int i = 0; i < 12000 && journal_lines(killed) < 3 && kill(pid, 0) == 0; ++i) usleep(50000);
  ASSERT_GE(journal_lines(killed), 3) << "the run did not get going";
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  usleep(200000);
  const int journaled = journal_lines(killed);
  ASSERT_LT(journaled, 8) << "the run finished before it was killed";
  EXPECT_FALSE(std::filesystem::exists(killed / "design.json"));

  const CliRun r = run("design --resume " + killed.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(without_timings(killed / "design.json"), without_timings(whole / "design.json"));
  const auto t = nlohmann::json::parse(read(killed / "design.json"))["timings"];
  EXPECT_EQ(t["evaluations_from_journal"], journaled);
  EXPECT_EQ(t["evaluations_run_now"], 8 - journaled);
  EXPECT_EQ(read(killed / "alignment" / "grasps.csv"), read(whole / "alignment" / "grasps.csv"));
}

TEST(Cli, DesignRefusesBadOptions) {
  EXPECT_EQ(run("design " + scen("cube") + " --method ifm --algorithm simplex --budget 2 -o /tmp/ff-design-bad").code, 2);
  EXPECT_EQ(run("design --resume /nonexistent-ff-dir").code, 2);
  EXPECT_EQ(run("design --resume /tmp --method ifm").code, 2);
}

// The same evaluation twice, and with 1 and 2 threads: evaluation.json byte for byte equal
// once the timings are removed.
TEST(Cli, EvaluationIsReproducibleAndThreadIndependent) {
  ff::test::TempDir dir;
  std::string outputs[3];
  const char* threads[3] = {"1", "2", "2"};
  for (int i = 0; i < 3; ++i) {
    const auto out = dir / ("e" + std::to_string(i));
    const CliRun r = run("evaluate " + scen("bracket") + " --method pfo --grasps 12 --threads " + threads[i] + " -o " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    nlohmann::json j = nlohmann::json::parse(read(out / "evaluation.json"));
    j.erase("timings");
    outputs[i] = j.dump(2);
  }
  EXPECT_EQ(outputs[0], outputs[1]);
  EXPECT_EQ(outputs[1], outputs[2]);
}

TEST(Cli, CompareWritesPairwiseAgreementAndPoseDifferences) {
  ff::test::TempDir dir;
  const CliRun r = run("compare " + scen("cube") + " --method ifm --engines ode,bullet -o " + dir.path().string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(read(dir / "compare.json"));
  EXPECT_EQ(j["grasps"], 10);
  ASSERT_EQ(j["pairs"].size(), 1u);
  const auto& p = j["pairs"][0];
  int total = 0, same = 0;
  for (const auto& [a, row] : p["confusion"].items())
    for (const auto& [b, n] : row.items()) {
      total += n.get<int>();
      if (a == b) same += n.get<int>();
    }
  EXPECT_EQ(total, 10);
  EXPECT_DOUBLE_EQ(p["same_outcome_pct"].get<double>(), 10.0 * same);  // the confusion table's diagonal
  // the cube has no free axes: its outcome is the strict reading's
  EXPECT_DOUBLE_EQ(p["same_outcome_pct_by_reading"]["strict"].get<double>(), p["same_outcome_pct"].get<double>());
  EXPECT_TRUE(p["same_outcome_pct_by_reading"].contains("code"));
  for (const char* e : {"ode", "bullet"})
    EXPECT_DOUBLE_EQ(j["engines"][e]["readings"]["strict"]["success_pct"].get<double>(), j["engines"][e]["success_pct"].get<double>());
  EXPECT_TRUE(p["pose_difference_mm"].contains("p95"));
  for (const char* e : {"ode", "bullet"}) {
    for (const auto& c : j["engines"][e]["physics_checks"]) EXPECT_TRUE(c["pass"].get<bool>()) << e << ' ' << c.dump();
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "compare.svg"));
  EXPECT_NE(read(dir / "report.md").find("ode vs bullet"), std::string::npos);
  EXPECT_EQ(run("compare " + scen("cube") + " --engines ode,nosuch -o " + (dir / "x").string()).code, 2);
}

// kill -9 in the middle of align: no output file is left half-written (each is written whole
// and renamed), and running it again gives the same results as a run that was not killed.
TEST(Cli, AlignKilledLeavesNothingPartialAndRerunsToTheSameResult) {
  ff::test::TempDir dir;
  const auto killed = dir / "killed", whole = dir / "whole";
  const std::string args = "align " + scen("bracket") + " --method pfo --every 10 -o ";
  const auto log = dir / "stderr.log";
  const std::string cmd =
      std::string(FF_BINARY_DIR) + "/fingerforge " + args + killed.string() + " >/dev/null 2>" + log.string() + " & echo $!";
  FILE* p = popen(cmd.c_str(), "r");
  int pid = 0;
  ASSERT_EQ(fscanf(p, "%d", &pid), 1);
  pclose(p);
  // kill it while the sweeps run: once its progress log says the batch began (not after a fixed
  // time, which a loaded machine can outlast), and check the batch had not finished by then
  for (int i = 0; i < 1200 && read(log).find("align bracket: 130 grasps") == std::string::npos; ++i) usleep(50000);
  usleep(300000);
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  usleep(200000);
  const std::string progress = read(log);
  ASSERT_NE(progress.find("align bracket: 130 grasps"), std::string::npos) << "the sweeps never began: " << progress;
  ASSERT_EQ(progress.find("grasps in"), std::string::npos) << "the sweeps had finished before the kill: " << progress;
  for (const char* f : {"grasps.csv", "summary.json", "table.md", "alignment.svg"})
    EXPECT_FALSE(std::filesystem::exists(killed / f)) << f << " written before the sweeps finished";
  if (std::filesystem::exists(killed))
    for (const auto& e : std::filesystem::directory_iterator(killed)) ADD_FAILURE() << "left behind: " << e.path();
  ASSERT_EQ(run(args + killed.string()).code, 0);
  ASSERT_EQ(run(args + whole.string()).code, 0);
  EXPECT_EQ(read(killed / "grasps.csv"), read(whole / "grasps.csv"));
}
