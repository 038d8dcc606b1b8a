// Running external tools (openscad) with a time bound and captured output.
#pragma once
#include <string>
#include <vector>

namespace ff {

struct ProcessResult {
  int exit_code = -1;  ///< -1 when killed or not started
  bool timed_out = false;
  std::string out, err;
};

/// Runs argv[0] (looked up in PATH) with the given arguments; kills it after timeout_s.
ProcessResult run_process(const std::vector<std::string>& argv, double timeout_s);

}  // namespace ff
