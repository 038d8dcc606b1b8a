// fingerforge: the command-line program. Each subcommand lives in its own cmd_*.cpp; this file
// parses, and chooses where grasp batches run: threads (default), MPI ranks (started by
// mpirun), one shard of a job array (--shard), or records read back from shards (merge).
#include <cstdio>
#include <string>
#include <vector>

#include "common.hpp"
#include "fingerforge/sdk/error.hpp"
#include "fingerforge/batch_runner.hpp"
#include "fingerforge/mesh_io.hpp"
#include "mpi_run.hpp"
#include "shard.hpp"

namespace {

using namespace ff::cli;

// The command line without the options that do not change what a run computes (where its
// shard goes, which slice): what shards must agree on and what merge runs again.
std::vector<std::string> without_run_options(const std::vector<std::string>& args) {
  std::vector<std::string> out;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    bool dropped = false;
    for (const char* opt : {"--shard", "--shard-file", "--mpi-timeout"}) {
      const std::string o = opt;
      if (a == o) {
        ++i;  // and its value
        dropped = true;
      } else if (a.rfind(o + "=", 0) == 0) {
        dropped = true;
      }
    }
    if (!dropped) out.push_back(a);
  }
  return out;
}

int run_cli(const std::vector<std::string>& args, MpiScope& mpi, bool merging) {
  CLI::App app{"fingerforge: design parallel-gripper fingers in simulation"};
  app.require_subcommand(1);
  app.fallthrough();  // the options below may follow the subcommand
  bool verbose = false, quiet = false;
  std::string shard, shard_file;
  double mpi_timeout_s = 1800;
  app.add_flag("-v,--verbose", verbose, "More log lines on stderr");
  app.add_flag("-q,--quiet", quiet, "No log lines on stderr, errors only");
  app.add_option("--shard", shard,
                 "i/N: simulate only the i-th of N slices of each grasp batch and write a shard file instead of the "
                 "outputs (simulate --perturb, evaluate, align, compare); fingerforge merge combines them");
  app.add_option("--shard-file", shard_file, "Where --shard writes its records (default: shard-i-of-N.jsonl)");
  app.add_option("--mpi-timeout", mpi_timeout_s,
                 "Under mpirun: seconds a rank may hold a chunk of grasps without answering before the run is ended (0: never)")
      ->check(CLI::NonNegativeNumber);
  app.set_version_flag("--version", "fingerforge 0.1.0 (build " + build_id() + ")");

  const std::vector<Command> commands{
      add_plugins_command(app), add_mesh_command(app),     add_validate_command(app), add_fingers_command(app),
      add_scene_command(app),   add_evaluate_command(app), add_align_command(app),    add_design_command(app),
      add_compare_command(app), add_simulate_command(app), add_report_command(app), add_init_command(app),
  };
  auto* merge = app.add_subcommand("merge", "Combine the shard files of one --shard i/N run into the outputs a single run writes");
  std::vector<std::string> shard_files;
  merge->add_option("SHARDS", shard_files, "Every shard file of the run (shard-1-of-N.jsonl ...)")->required();

  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  g_command_line = "fingerforge";
  for (std::size_t i = 1; i < args.size(); ++i) g_command_line += " " + args[i];
  try {
    app.parse(static_cast<int>(argv.size()), const_cast<char**>(argv.data()));
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitInput;
  }
  g_verbosity = quiet ? Verbosity::Quiet : verbose ? Verbosity::Verbose : Verbosity::Normal;
  if (mpi.active()) {
    mpi.set_timeout_s(mpi_timeout_s);
    if (mpi.rank() > 0) {
      g_verbosity = Verbosity::Quiet;
      g_program = "fingerforge rank " + std::to_string(mpi.rank());
    }
  }

  if (merge->parsed()) {
    return guarded([&] {
      if (merging) throw ff::InputError("merge: the shards record a merge command");
      if (mpi.active()) throw ff::InputError("merge runs in one process (it simulates nothing); start it without mpirun");
      MergedShards m = read_shards(shard_files);
      ff::set_batch_runner(m.runner);
      std::vector<std::string> again{args[0]};
      again.insert(again.end(), m.argv.begin(), m.argv.end());
      log("merge: " + std::to_string(shard_files.size()) + " shards of: fingerforge " + [&] {
        std::string s;
        for (const auto& a : m.argv) s += (s.empty() ? "" : " ") + a;
        return s;
      }());
      return run_cli(again, mpi, true);
    });
  }

  const Command* chosen = nullptr;
  for (const auto& c : commands)
    if (c.app->parsed()) chosen = &c;
  if (!chosen) return kExitInput;
  if (mpi.active() && mpi.rank() == 0) {
    // Said first, so that a log shows the run was shared out and how wide: --threads is per rank
    // (0 or absent: every core of the rank's machine; this is rank 0's).
    const CLI::Option* t = chosen->app->get_option_no_throw("--threads");
    const int threads = ff::batch_threads(t && t->count() > 0 ? t->as<int>() : 0);
    log("mpi: " + std::to_string(mpi.size()) + " ranks x " + std::to_string(threads) + " threads (rank 0's; each rank its own --threads)");
  }
  if (shard.empty()) return guarded(chosen->run);

  std::shared_ptr<ShardRunner> runner;
  const int rc = guarded([&] {
    const std::string name = chosen->app->get_name();
    if (name != "simulate" && name != "evaluate" && name != "align" && name != "compare")
      throw ff::InputError("--shard: '" + name + "' does not run independent grasp batches; simulate --perturb, evaluate, align "
                           "and compare do (design's evaluations follow each other: run it under mpirun instead)");
    if (mpi.active()) throw ff::InputError("--shard and mpirun are two ways of sharing one run out; use one");
    const ShardSpec spec = parse_shard(shard);
    if (shard_file.empty())
      shard_file = "shard-" + std::to_string(spec.index) + "-of-" + std::to_string(spec.count) + ".jsonl";
    runner = std::make_shared<ShardRunner>(spec, without_run_options(args));
    ff::set_batch_runner(runner);
    // A shard's own outputs would hold a slice dressed as a whole: off, stdout too.
    ff::set_writes_outputs(false);
    std::fflush(stdout);
    if (!std::freopen("/dev/null", "w", stdout)) throw ff::RuntimeError("--shard: cannot silence stdout");
    return chosen->run();
  });
  if (rc != kExitOk) return rc;
  return guarded([&] {
    log(runner->write(shard_file));
    return kExitOk;
  });
}

}  // namespace

int main(int argc, char** argv) {
  MpiScope mpi(argc, argv);
  const std::vector<std::string> args(argv, argv + argc);
  const int rc = run_cli(args, mpi, false);
  if (rc == kExitOk) mpi.finalize();
  return rc;
}
