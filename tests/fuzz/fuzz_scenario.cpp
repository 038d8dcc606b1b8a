// libFuzzer target: the scenario parser. The input is a scenario YAML text in a folder that
// holds the files a scenario may name (cube.stl, gripper.urdf); it must parse or be refused
// with an InputError naming the problem.
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "fingerforge/sdk/error.hpp"
#include "fingerforge/scenario.hpp"
#include "fuzz_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir = ff::fuzz::fixture_dir();
  try {
    (void)ff::parse_scenario(std::string(reinterpret_cast<const char*>(data), size), dir / "scenario.yaml");
  } catch (const ff::InputError&) {
  }
  return 0;
}
