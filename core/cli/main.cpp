// fingerforge: the command-line program. Each subcommand lives in its own cmd_*.cpp.
#include <vector>

#include "common.hpp"

int main(int argc, char** argv) {
  CLI::App app{"fingerforge: design parallel-gripper fingers in simulation"};
  app.require_subcommand(1);
  bool verbose = false, quiet = false;
  app.add_flag("-v,--verbose", verbose, "More log lines on stderr");
  app.add_flag("-q,--quiet", quiet, "No log lines on stderr, errors only");
  app.set_version_flag("--version", "fingerforge 0.1.0");

  const std::vector<ff::cli::Command> commands{
      ff::cli::add_plugins_command(app),
      ff::cli::add_mesh_command(app),
      ff::cli::add_validate_command(app),
      ff::cli::add_fingers_command(app),
      ff::cli::add_scene_command(app),
      ff::cli::add_evaluate_command(app),
      ff::cli::add_align_command(app),
      ff::cli::add_design_command(app),
      ff::cli::add_compare_command(app),
      ff::cli::add_simulate_command(app),
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : ff::cli::kExitInput;
  }
  ff::cli::g_verbosity = quiet ? ff::cli::Verbosity::Quiet : verbose ? ff::cli::Verbosity::Verbose : ff::cli::Verbosity::Normal;
  for (const auto& c : commands)
    if (c.app->parsed()) return ff::cli::guarded(c.run);
  return ff::cli::kExitInput;
}
