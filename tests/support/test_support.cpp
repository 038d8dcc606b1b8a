#include "test_support.hpp"

#include <fstream>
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

void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

std::filesystem::path source_dir() { return FF_SOURCE_DIR; }
std::filesystem::path scenario(const std::string& name) { return source_dir() / "scenarios" / name / "scenario.yaml"; }

}  // namespace ff::test
