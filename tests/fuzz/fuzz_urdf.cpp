// libFuzzer target: the URDF gripper reader. The input is written as the gripper's URDF file
// of a fixed, valid scenario, which must then parse or be refused with an InputError.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "fingerforge/sdk/error.hpp"
#include "fingerforge/scenario.hpp"
#include "fuzz_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir = ff::fuzz::fixture_dir();
  { std::ofstream(dir / "fuzzed.urdf", std::ios::binary).write(reinterpret_cast<const char*>(data), static_cast<long>(size)); }
  try {
    (void)ff::parse_scenario(ff::fuzz::scenario_text("fuzzed.urdf"), dir / "scenario.yaml");
  } catch (const ff::InputError&) {
  }
  return 0;
}
