// Helpers shared by the tests: temp folders, file writers, paths into the source tree.
#pragma once
#include <filesystem>
#include <string>

namespace ff::test {

/// A fresh folder under the system temp dir, removed at exit of the test.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/// What a shell command line did: exit code (-1 if killed by a signal), stdout, stderr.
struct ShellRun {
  int code = -1;
  std::string out, err;
};
/// Runs `command_line` with /bin/sh, stdout captured, stderr through a temp file.
ShellRun run_shell(const std::string& command_line);

void write_text(const std::filesystem::path& p, const std::string& text);
std::filesystem::path source_dir();
std::filesystem::path scenario(const std::string& name);  ///< scenarios/<name>/scenario.yaml

}  // namespace ff::test
