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

namespace ff {
struct Scenario;
struct TriMesh;
}
namespace ff::test {
/// The closed solid an OpenSCAD program makes, written as DIR/NAME.scad and rendered (the tests'
/// finger and part shapes written as code).
TriMesh scad_solid(const TempDir& dir, const std::string& name, const std::string& code);
/// Sets `fingers.<dotted path>` of a loaded scenario's plugin sections to the YAML `value` (a
/// scalar or a flow map), creating maps on the way, replacing a key in place (file order kept).
void set_section(Scenario& s, const std::string& dotted_path, const std::string& yaml_value);
/// The IFM height-field cell the scenario asks for (fingers.ifm.cell_mm, default 0.5 mm), m.
double ifm_cell_m(const Scenario& s);

}  // namespace ff::test
