#include "test_support.hpp"

#include "fingerforge/meshes.hpp"
#include "fingerforge/scenario.hpp"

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

TriMesh scad_solid(const TempDir& dir, const std::string& name, const std::string& code) {
  const auto file = dir / (name + ".scad");
  write_text(file, code);
  return load_solid(file, name);
}

std::filesystem::path source_dir() { return FF_SOURCE_DIR; }
std::filesystem::path scenario(const std::string& name) { return source_dir() / "scenarios" / name / "scenario.yaml"; }

}  // namespace ff::test

namespace ff::test {

void set_section(Scenario& s, const std::string& dotted_path, const std::string& yaml_value) {
  std::vector<std::string> keys;
  for (std::size_t a = 0; a <= dotted_path.size();) {
    const std::size_t b = std::min(dotted_path.find('.', a), dotted_path.size());
    keys.push_back(dotted_path.substr(a, b - a));
    a = b + 1;
  }
  SectionNode* node = &s.fingers.sections[keys.front()];
  for (std::size_t i = 1; i < keys.size(); ++i) {
    if (node->kind != SectionNode::Kind::Map) *node = SectionNode{SectionNode::Kind::Map, "", {}, {}, 0, 0};
    SectionNode* next = nullptr;
    for (std::size_t k = 0; k < node->keys.size(); ++k)
      if (node->keys[k] == keys[i]) next = &node->items[k];
    if (!next) {
      node->keys.push_back(keys[i]);
      node->items.emplace_back();
      next = &node->items.back();
    }
    node = next;
  }
  *node = parse_section(yaml_value, s.file);
}

double ifm_cell_m(const Scenario& s) {
  const auto it = s.fingers.sections.find("ifm");
  const SectionNode* cell = it == s.fingers.sections.end() ? nullptr : it->second.find("cell_mm");
  return cell ? std::stod(cell->scalar) * 1e-3 : 0.5e-3;
}

}  // namespace ff::test
