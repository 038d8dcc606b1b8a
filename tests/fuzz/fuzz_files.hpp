// The files the scenario and URDF fuzz targets parse against: a private folder with a cube STL
// and the default gripper URDF, and a minimal valid scenario naming them.
#pragma once
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "fingerforge/mesh.hpp"
#include "fingerforge/mesh_io.hpp"

namespace ff::fuzz {

inline std::string gripper_urdf() {
  return R"(<robot name="g"><link name="base"/><link name="l"/><link name="r"/>
<joint name="jl" type="prismatic"><parent link="base"/><child link="l"/><axis xyz="1 0 0"/><limit lower="0" upper="0.01" effort="50" velocity="0.1"/></joint>
<joint name="jr" type="prismatic"><parent link="base"/><child link="r"/><axis xyz="-1 0 0"/><limit lower="0" upper="0.01" effort="50" velocity="0.1"/></joint>
</robot>)";
}

inline std::string scenario_text(const std::string& urdf) {
  return "name: f\nobject: {mesh: cube.stl, mass_g: 50}\ngripper: {urdf: " + urdf +
         "}\nfingers:\n  base:\n    left: {shape: block, size_mm: [10, 20, 50]}\n    right: {shape: round, diameter_mm: 10, "
         "length_mm: 50}\ngrasp: {nominal: {xyz_mm: [0, 0, 20], rpy_deg: [180, 0, 0]}}\n";
}

inline std::filesystem::path fixture_dir() {
  const auto dir = std::filesystem::temp_directory_path() / ("ff-fuzz-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  write_stl(dir / "cube.stl", make_box_mesh(Vec3(0.015, 0.015, 0.015)));
  std::ofstream(dir / "gripper.urdf") << gripper_urdf();
  return dir;
}

}  // namespace ff::fuzz
