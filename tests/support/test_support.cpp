#include "test_support.hpp"

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <random>
#include <unistd.h>

namespace ff::test {

TempDir::TempDir() {
  static int counter = 0;
  path_ = std::filesystem::temp_directory_path() /
          ("fftest-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  std::filesystem::create_directories(path_);
}
TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

ShellRun run_shell(const std::string& command_line) {
  TempDir dir;
  const std::string cmd = "{ " + command_line + " ; } 2>" + (dir / "err").string();
  ShellRun r;
  FILE* p = popen(cmd.c_str(), "r");
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream e(dir / "err", std::ios::binary);
  r.err.assign(std::istreambuf_iterator<char>(e), {});
  return r;
}

void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

std::filesystem::path source_dir() { return FF_SOURCE_DIR; }
std::filesystem::path scenario(const std::string& name) { return source_dir() / "scenarios" / name / "scenario.yaml"; }

}  // namespace ff::test
