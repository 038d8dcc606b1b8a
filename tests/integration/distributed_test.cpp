// Grasp batches past one process: under `mpirun -np 3` (loopback, oversubscribed) every command
// writes byte for byte what the threaded run writes (wall times aside); a killed or hung rank
// ends the run with a message and nothing written; shards of a job array merge into exactly
// the single run's outputs, and shards that do not belong together are refused.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <cctype>
#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

using Outcome = ff::test::ShellRun;

// Runs a bash command line (the scripts below use bash's $(...) and job control).
Outcome sh(const std::string& line) {
  std::string cmd = "bash -c '";
  cmd += line;
  cmd += '\'';
  return ff::test::run_shell(cmd);
}

const std::string kBin = std::string(FF_BINARY_DIR) + "/fingerforge";
const std::string kMpirun = "mpirun --allow-run-as-root --oversubscribe -np 3 ";
std::string scen(const std::string& name) { return ff::test::scenario(name).string(); }

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// Wall times are the one thing two identical runs do not share: dropped from JSON (and JSON
// lines) before comparing; every other file is compared byte for byte.
void drop_wall_times(nlohmann::json& j) {
  if (j.is_object()) {
    j.erase("wall_s");
    j.erase("timings");
    for (auto& [k, v] : j.items()) drop_wall_times(v);
  } else if (j.is_array()) {
    for (auto& v : j) drop_wall_times(v);
  }
}
std::string comparable(const fs::path& p) {
  const std::string text = read(p);
  const std::string ext = p.extension().string();
  if (ext != ".json" && ext != ".jsonl") return text;
  std::string out;
  std::istringstream in(text);
  if (ext == ".json") {
    nlohmann::json j = nlohmann::json::parse(text);
    drop_wall_times(j);
    return j.dump(1);
  }
  for (std::string line; std::getline(in, line);) {
    nlohmann::json j = nlohmann::json::parse(line);
    drop_wall_times(j);
    out += j.dump() + "\n";
  }
  return out;
}

// Every file of `a` is in `b` with the same content (and no more files).
void expect_same_outputs(const fs::path& a, const fs::path& b) {
  std::vector<std::string> names_a, names_b;
  // source.json and report/ hold the run's date, command line (its -o folder) and wall time;
  // everything they show comes from the files compared here (replays/ and scene/ among them).
  auto listed = [](const fs::path& d, std::vector<std::string>& names) {
    for (const auto& e : fs::directory_iterator(d))
      if (e.path().filename() != "source.json" && e.path().filename() != "report") names.push_back(e.path().filename().string());
  };
  listed(a, names_a);
  listed(b, names_b);
  std::sort(names_a.begin(), names_a.end());
  std::sort(names_b.begin(), names_b.end());
  ASSERT_FALSE(names_a.empty()) << a;
  EXPECT_EQ(names_a, names_b);
  for (const std::string& n : names_a) {
    if (fs::is_directory(a / n)) {
      expect_same_outputs(a / n, b / n);
      continue;
    }
    EXPECT_TRUE(comparable(a / n) == comparable(b / n)) << n << " differs between " << a << " and " << b;
  }
}

// dir/<stem><i>.jsonl (built with += : g++ 12 warns, falsely, on "s" + std::to_string(i))
std::string numbered(const fs::path& dir, const std::string& stem, int i) {
  std::string name = stem;
  name += std::to_string(i);
  name += ".jsonl";
  return (dir / name).string();
}

// The text with the number before the first " s\n" removed (the wall time of evaluate's summary
// line). By hand: std::regex trips g++ 12's -Wmaybe-uninitialized under the sanitizer build.
std::string without_wall_time(std::string text) {
  const std::size_t end = text.find(" s\n");
  if (end == std::string::npos) return text;
  std::size_t begin = end;
  while (begin > 0 && (std::isdigit(static_cast<unsigned char>(text[begin - 1])) || text[begin - 1] == '.')) --begin;
  return text.erase(begin, end - begin);
}

bool have_mpi() {
#ifdef FF_TEST_MPI
  return true;
#else
  return false;
#endif
}

// The text without its "report: PATH" line.
std::string without_report_path(std::string text) {
  const std::size_t b = text.find("report: ");
  if (b == std::string::npos) return text;
  const std::size_t e = text.find('\n', b);
  return text.erase(b, e == std::string::npos ? std::string::npos : e - b + 1);
}

}  // namespace

#define REQUIRE_MPI()                                                                          \
  if (!have_mpi()) GTEST_SKIP() << "this build has no MPI (libopenmpi-dev was not found)";     \
  ASSERT_EQ(sh("command -v mpirun").code, 0) << "the build has MPI but mpirun is not installed"

TEST(Distributed, EvaluateUnderMpiIsByteIdenticalToThreads) {
  REQUIRE_MPI();
  ff::test::TempDir d;
  const std::string args = " evaluate " + scen("bracket") + " --method pfo --grasps 30 --threads 1 -o ";
  const Outcome one = sh(kBin + args + (d / "threads").string());
  ASSERT_EQ(one.code, 0) << one.err;
  const Outcome mpi = sh(kMpirun + kBin + args + (d / "mpi").string());
  ASSERT_EQ(mpi.code, 0) << mpi.err;
  // a log of the mpirun run says so first: how many ranks, and how many threads each
  EXPECT_EQ(mpi.err.rfind("mpi: 3 ranks x 1 threads", 0), 0u) << mpi.err;
  EXPECT_EQ(one.err.find("ranks x"), std::string::npos) << one.err;
  // stdout too, but for the wall time in its first line ("...: 12.8 s") and the report's path
  // in its last (it names the -o folder)
  EXPECT_EQ(without_report_path(without_wall_time(one.out)), without_report_path(without_wall_time(mpi.out)));
  expect_same_outputs(d / "threads", d / "mpi");
}

TEST(Distributed, AlignSweepSubsetUnderMpiIsByteIdentical) {
  REQUIRE_MPI();
  ff::test::TempDir d;
  const std::string args = " -q align " + scen("bracket") + " --method pfo --every 25 --threads 1 -o ";
  ASSERT_EQ(sh(kBin + args + (d / "threads").string()).code, 0);
  const Outcome mpi = sh(kMpirun + kBin + args + (d / "mpi").string());
  ASSERT_EQ(mpi.code, 0) << mpi.err;
  expect_same_outputs(d / "threads", d / "mpi");
}

TEST(Distributed, ShortDesignUnderMpiIsByteIdentical) {
  REQUIRE_MPI();
  ff::test::TempDir d;
  const std::string args =
      " -q design " + scen("bracket") + " --method pfo --budget 3 --grasps 8 --no-align --threads 1 -o ";
  ASSERT_EQ(sh(kBin + args + (d / "threads").string()).code, 0);
  const Outcome mpi = sh(kMpirun + kBin + args + (d / "mpi").string());
  ASSERT_EQ(mpi.code, 0) << mpi.err;
  expect_same_outputs(d / "threads", d / "mpi");
  // Only rank 0 printed: one summary, not three.
  EXPECT_EQ(mpi.out.find("after 3 evaluations"), mpi.out.rfind("after 3 evaluations")) << mpi.out;
}

// Starts a 3-rank evaluate in the background, waits until its batch runs, does `action` to the
// process of rank `rank`, and returns how the run ended. The batch must outlast the 2 s wait
// before the action: 1 000 PFO grasps (100 took 1.2 s on three ranks once a held part sleeps,
// 2026-12-24, and the run ended before the kill).
Outcome disturb_rank(const fs::path& out, int rank, const std::string& action, const std::string& extra) {
  const std::string log = out.string() + ".log";
  std::ostringstream s;
  s << "timeout 180 " << kMpirun << kBin << " evaluate " << scen("bracket") << " --method pfo --grasps 1000 --threads 1 " << extra << " -o "
    << out.string() << " 2>" << log << " & mp=$!; "
    << "pid=; for k in $(seq 1 600); do "
    << "  for p in $(pgrep -f \"" << out.string() << "\"); do "
    << "    tr \"\\0\" \"\\n\" </proc/$p/environ 2>/dev/null | grep -qx OMPI_COMM_WORLD_RANK=" << rank << " && pid=$p; done; "
    << "  [ -n \"$pid\" ] && grep -q \"1000 grasps\" " << log << " && break; sleep 0.1; done; "
    << "sleep 2; kill " << action << " $pid; wait $mp; rc=$?; kill -9 $pid 2>/dev/null; cat " << log << " >&2; exit $rc";
  return sh(s.str());
}

TEST(Distributed, KilledRankEndsTheRunWithTheGraspsInFlightAndWritesNothing) {
  REQUIRE_MPI();
  ff::test::TempDir d;
  const Outcome r = disturb_rank(d / "out", 1, "-9", "");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("rank 1"), std::string::npos) << r.err;          // mpirun names the rank that died
  EXPECT_NE(r.err.find("grasps in flight"), std::string::npos) << r.err;  // rank 0 names what it held
  EXPECT_FALSE(fs::exists(d / "out" / "evaluation.json"));
}

// The timeout must exceed what a chunk takes on a loaded machine (a 3 s timeout fired on a
// rank that was merely slow while ctest ran another test beside it): 15 s.
TEST(Distributed, HungRankIsTimedOutWithAMessageNamingIt) {
  REQUIRE_MPI();
  ff::test::TempDir d;
  const Outcome r = disturb_rank(d / "out", 2, "-STOP", "--mpi-timeout 15");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("MPI rank 2 has not"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "out" / "evaluation.json"));
}

TEST(Distributed, ShardsMergeIntoTheSingleRunAndMismatchesAreRefused) {
  ff::test::TempDir d;
  const std::string cmd = kBin + " -q evaluate " + scen("bracket") + " --method pfo --grasps 20 --threads 2 -o ";
  ASSERT_EQ(sh(cmd + (d / "single").string()).code, 0);
  for (int i = 1; i <= 3; ++i) {
    const Outcome r = sh(cmd + (d / "merged").string() + " --shard " + std::to_string(i) + "/3 --shard-file " +
                     numbered(d.path(), "s", i));
    ASSERT_EQ(r.code, 0) << r.err;
  }
  EXPECT_FALSE(fs::exists(d / "merged" / "evaluation.json")) << "a shard writes its records only";
  const std::string s1 = (d / "s1.jsonl").string(), s2 = (d / "s2.jsonl").string(), s3 = (d / "s3.jsonl").string();
  const Outcome m = sh(kBin + " -q merge " + s1 + " " + s2 + " " + s3);
  ASSERT_EQ(m.code, 0) << m.err;
  expect_same_outputs(d / "single", d / "merged");

  // A missing shard, a shard given twice, another seed, another slicing: refused, exit 2.
  const Outcome missing = sh(kBin + " merge " + s1 + " " + s3);
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("shard 2/3 is missing"), std::string::npos) << missing.err;
  const Outcome twice = sh(kBin + " merge " + s1 + " " + s1 + " " + s2);
  EXPECT_EQ(twice.code, 2);
  EXPECT_NE(twice.err.find("given twice"), std::string::npos) << twice.err;
  ASSERT_EQ(sh(cmd + (d / "x").string() + " --seed 7 --shard 2/3 --shard-file " + (d / "seed7.jsonl").string()).code, 0);
  const Outcome seed = sh(kBin + " merge " + s1 + " " + (d / "seed7.jsonl").string() + " " + s3);
  EXPECT_EQ(seed.code, 2);
  EXPECT_NE(seed.err.find("another command"), std::string::npos) << seed.err;
  ASSERT_EQ(sh(cmd + (d / "merged").string() + " --shard 2/4 --shard-file " + (d / "of4.jsonl").string()).code, 0);
  const Outcome slicing = sh(kBin + " merge " + s1 + " " + (d / "of4.jsonl").string() + " " + s3);
  EXPECT_EQ(slicing.code, 2);
  EXPECT_NE(slicing.err.find("slicing"), std::string::npos) << slicing.err;
  // A shard of another build (its header says so): refused, by both the others and this program.
  {
    std::string text = read(s2);
    const std::size_t at = text.find("\"build\":\"");
    ASSERT_NE(at, std::string::npos);
    text.insert(at + 9, "other-");
    ff::test::write_text(d / "other-build.jsonl", text);
  }
  const Outcome build = sh(kBin + " merge " + s1 + " " + (d / "other-build.jsonl").string() + " " + s3);
  EXPECT_EQ(build.code, 2);
  EXPECT_NE(build.err.find("made by build other-"), std::string::npos) << build.err;
  // Inputs changed after the shards ran: the batch's fingerprint no longer matches.
  ff::test::TempDir scen_copy;
  for (const char* part : {"bracket", "common"})  // the scenario and the gripper URDF it names
    fs::copy(ff::test::source_dir() / "scenarios" / part, scen_copy.path() / part, fs::copy_options::recursive);
  const std::string copied = (scen_copy.path() / "bracket" / "scenario.yaml").string();
  const std::string cmd2 = kBin + " -q evaluate " + copied + " --method pfo --grasps 20 --threads 2 -o " + (d / "c").string();
  for (int i = 1; i <= 2; ++i)
    ASSERT_EQ(sh(cmd2 + " --shard " + std::to_string(i) + "/2 --shard-file " + numbered(d.path(), "c", i)).code, 0);
  {
    std::ofstream app(copied, std::ios::app);
    app << "# edited after the shards ran\n";
  }
  const Outcome changed = sh(kBin + " merge " + (d / "c1.jsonl").string() + " " + (d / "c2.jsonl").string());
  EXPECT_EQ(changed.code, 2);
  EXPECT_NE(changed.err.find("changed since the shards ran"), std::string::npos) << changed.err;
  EXPECT_FALSE(fs::exists(d / "c" / "evaluation.json"));
}

TEST(Distributed, ShardRefusesCommandsWithoutIndependentBatches) {
  ff::test::TempDir d;
  const Outcome r = sh(kBin + " design " + scen("bracket") + " --method pfo --shard 1/2 -o " + (d / "x").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("run it under mpirun"), std::string::npos) << r.err;
  const Outcome bad = sh(kBin + " evaluate " + scen("bracket") + " --shard 3/2");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("1 <= i <= N"), std::string::npos) << bad.err;
}
