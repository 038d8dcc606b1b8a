// The HTML report's data end to end through the program: what align and evaluate write for it,
// that each recorded replay is the run's own grasp (same outcome and pose error as its row of
// the run's table), `fingerforge report DIR --replay` on demand, and bad input. The page
// itself is tested in a browser by tests/report/report_browser_test.mjs.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <vector>

#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using ff::test::ShellRun;

ShellRun run(const std::string& args) { return ff::test::run_shell(std::string(FF_BINARY_DIR) + "/fingerforge " + args); }

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// The object report-data.js assigns to window.FF_REPORT.
nlohmann::json report_data(const fs::path& dir) {
  const std::string text = read(dir / "report" / "report-data.js");
  const std::string head = "window.FF_REPORT = ";
  const std::size_t b = text.find(head), e = text.rfind(";\n");
  EXPECT_NE(b, std::string::npos);
  EXPECT_NE(e, std::string::npos);
  return nlohmann::json::parse(text.substr(b + head.size(), e - b - head.size()));
}

struct Row {
  std::string axis, outcome;
  double offset = 0, error_mm = 0, error_deg = 0;
};
// grasps.csv of an align run: axis,offset,unit,outcome,reason,pose_error_mm,pose_error_deg
std::vector<Row> table(const fs::path& csv) {
  std::istringstream in(read(csv));
  std::string line;
  std::getline(in, line);
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f(1);
    for (char c : line) {
      if (c == ',') f.emplace_back();
      else f.back().push_back(c);
    }
    rows.push_back({f[0], f[3], std::stod(f[1]), std::stod(f[5]), std::stod(f[6])});
  }
  return rows;
}
// The k-th row along `axis`.
const Row& row_of(const std::vector<Row>& rows, const std::string& axis, std::size_t k) {
  std::size_t seen = 0;
  for (const Row& r : rows)
    if (r.axis == axis && seen++ == k) return r;
  throw std::runtime_error("no row " + std::to_string(k) + " along " + axis);
}
// The same number to the 6 significant digits grasps.csv keeps.
bool same6(double a, double b) { return std::abs(a - b) <= 5e-6 * std::max(std::abs(a), std::abs(b)) + 1e-300; }


void expect_replays_are_the_runs_grasps(const fs::path& d) {
  const std::vector<Row> rows = table(d / "grasps.csv");
  int sweeps = 0;
  for (const auto& e : fs::directory_iterator(d / "replays")) {
    const nlohmann::json t = nlohmann::json::parse(read(e.path()));
    EXPECT_EQ(t["format"], "fingerforge-trajectory");
    EXPECT_EQ(t["version"], 2);
    EXPECT_GT(t["frames"].size(), 50u) << e.path();
    EXPECT_EQ(t["frames"][0]["X_WB"].size(), 5u);
    EXPECT_EQ(t["frames"][0]["X_WB"][0].size(), 7u);
    if (t["grasp"]["kind"] != "sweep") continue;
    ++sweeps;
    const Row& r = row_of(rows, t["grasp"]["axis"], t["grasp"]["row"]);
    EXPECT_TRUE(same6(r.offset, t["grasp"]["offset"].get<double>())) << e.path();
    EXPECT_EQ(r.outcome, t["record"]["outcome"]) << e.path();
    EXPECT_TRUE(same6(r.error_mm, t["record"]["pose_error_mm"].get<double>()))
        << e.path() << ": " << r.error_mm << " in the table, " << t["record"]["pose_error_mm"] << " replayed";
    EXPECT_TRUE(same6(r.error_deg, t["record"]["pose_error_deg"].get<double>())) << e.path();
  }
  // the cube has two sweep axes; at least one grasp of each is replayed
  EXPECT_GE(sweeps, 2);
  EXPECT_TRUE(fs::exists(d / "replays" / "nominal.json"));
}

void expect_page_data(const fs::path& d) {
  const nlohmann::json R = report_data(d);
  EXPECT_EQ(R["kind"], "align");
  EXPECT_EQ(R["replay_order"][0], "nominal");
  ASSERT_EQ(R["scene"]["bodies"].size(), 5u);
  for (int b = 1; b < 5; ++b) {  // object, gripper base, fingers (the cube's fixture is a mesh too)
    ASSERT_TRUE(R["scene"]["bodies"][b]["stl"].is_string()) << b;
    const std::string stl = R["scene"]["bodies"][b]["stl"];
    const nlohmann::json scene = nlohmann::json::parse(read(d / "scene" / "scene.json"));
    const std::string file = read(d / "scene" / scene["bodies"][b]["file"].get<std::string>());
    ASSERT_GT(file.size(), 84u) << b;
    EXPECT_EQ(stl.size(), (file.size() + 2) / 3 * 4) << b;
  }
  std::size_t samples = 0, marked = 0;
  for (const auto& ax : R["alignment"]["axes"])
    for (const auto& s : ax["samples"]) {
      ++samples;
      if (!s["replay"].is_null()) {
        ++marked;
        EXPECT_TRUE(R["replays"].contains(s["replay"].get<std::string>())) << s;
      }
    }
  EXPECT_EQ(samples, table(d / "grasps.csv").size());
  EXPECT_GE(marked, 2u);
  for (const auto& e : fs::directory_iterator(d)) EXPECT_EQ(e.path().filename().string().rfind(".report", 0), std::string::npos);
}

TEST(ReportInput, AFolderNoRunWroteIsRefusedAndLeftAlone) {
  ff::test::TempDir d;
  const ShellRun r = run("report " + d.path().string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("source.json"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "report"));
  EXPECT_EQ(run("report " + (d / "nothing").string()).code, 2);
}

void expect_bad_replay_terms_refused(const fs::path& d) {
  const ShellRun a = run("report " + d.string() + " --replay q=1");
  EXPECT_EQ(a.code, 2);
  EXPECT_NE(a.err.find("no axis 'q'"), std::string::npos) << a.err;
  const ShellRun b = run("report " + d.string() + " --replay x");
  EXPECT_EQ(b.code, 2);
  EXPECT_NE(b.err.find("AXIS=OFFSET"), std::string::npos) << b.err;
}

TEST(ReportEvaluate, RecordsNominalBestAndWorstOfTheEvaluationSet) {
  ff::test::TempDir d;
  const ShellRun r = run("evaluate " + ff::test::scenario("cube").string() + " --grasps 6 --threads 2 --json -o " + (d / "e").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::accept(r.out)) << "--json keeps stdout JSON (the report's path goes to the log): " << r.out;
  EXPECT_NE(r.err.find("report: "), std::string::npos) << r.err;
  for (const char* id : {"nominal", "evaluation-best"}) EXPECT_TRUE(fs::exists(d / "e" / "replays" / (std::string(id) + ".json"))) << id;
  const nlohmann::json best = nlohmann::json::parse(read(d / "e" / "replays" / "evaluation-best.json"));
  EXPECT_NE(best["record"]["outcome"], "failure");
  const nlohmann::json R = report_data(d / "e");
  EXPECT_EQ(R["kind"], "evaluate");
  EXPECT_TRUE(R["quality"]["best"]["indices"].contains("S"));
}

// One align run of the cube (its 2 × 5 sweep grasps), shared by the tests of this suite.
class Report : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ff::test::TempDir();
    const ShellRun r = run("align " + ff::test::scenario("cube").string() + " --threads 2 -o " + (*dir_ / "align").string());
    ASSERT_EQ(r.code, 0) << r.err;
    ASSERT_NE(r.out.find("report: " + (*dir_ / "align" / "report" / "index.html").string()), std::string::npos) << r.out;
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path align_dir() { return *dir_ / "align"; }
  static ff::test::TempDir* dir_;
};
ff::test::TempDir* Report::dir_ = nullptr;

// One process per test (ctest): the checks of one run share it.
TEST_F(Report, AlignRunWritesReplaysOfItsOwnGraspsAndThePageData) {
  expect_replays_are_the_runs_grasps(align_dir());
  expect_page_data(align_dir());
  expect_bad_replay_terms_refused(align_dir());
}

TEST_F(Report, ReplayOnDemandRecordsTheAskedGraspAndMarksIt) {
  const fs::path d = align_dir();
  const nlohmann::json before = report_data(d);
  std::string axis;
  std::size_t k = 0;
  double offset = 0;
  for (const auto& ax : before["alignment"]["axes"]) {
    for (std::size_t i = 0; i < ax["samples"].size() && axis.empty(); ++i)
      if (ax["samples"][i]["replay"].is_null()) axis = ax["axis"], k = i, offset = ax["samples"][i]["offset"];
  }
  ASSERT_FALSE(axis.empty()) << "every sweep grasp has a replay already";
  char term[100];
  std::snprintf(term, sizeof term, "%s=%.6g", axis.c_str(), offset);
  const ShellRun r = run("report " + d.string() + " --replay " + term);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string id = "align-" + axis + "-" + std::to_string(k);
  ASSERT_TRUE(fs::exists(d / "replays" / (id + ".json"))) << r.out;
  const nlohmann::json t = nlohmann::json::parse(read(d / "replays" / (id + ".json")));
  const Row& row = row_of(table(d / "grasps.csv"), axis, k);
  EXPECT_EQ(row.outcome, t["record"]["outcome"]);
  EXPECT_TRUE(same6(row.error_mm, t["record"]["pose_error_mm"].get<double>()));
  const nlohmann::json after = report_data(d);
  for (const auto& ax : after["alignment"]["axes"])
    if (ax["axis"] == axis) {
      EXPECT_EQ(ax["samples"][k]["replay"], id);
    }
}

}  // namespace
