// Gripper presets (scenarios/grippers/*.yaml): a real parallel gripper as fingerforge needs it —
// stroke, grip-force range, the printed fingers' base shape, and how a finger is bolted to its jaw
// (the mounting interface, finger_mount.hpp). Every number in a preset names the source it came
// from (a public datasheet, or "fingerforge" for what this project chose, such as the base
// shape); a value no public source gives is listed under `not_given` and left out, never guessed.
// docs/init.md ("Gripper presets") describes the file; `fingerforge init --gripper NAME` uses it and writes the
// gripper's URDF from it.
#pragma once
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "fingerforge/finger_mount.hpp"
#include "fingerforge/scenario.hpp"

namespace ff {

struct GripperPreset {
  std::string name;         ///< file stem, e.g. "robotiq-2f-85"
  std::string description;
  std::filesystem::path file;
  std::map<std::string, std::string> sources;  ///< id → document (title, section, address)
  double stroke_m = 0;      ///< total: change of the gap between the fingers
  double force_min_N = 0, force_max_N = 0;  ///< grip force range (per finger, as datasheets give it)
  double force_default_N = 0;               ///< what init uses unless told (fingerforge's choice)
  FingerShape finger;       ///< the printed fingers' base shape (both fingers)
  double tcp_depth_m = 0.01;
  double finger_mass_kg = 0.05;
  std::optional<MountInterface> mount;      ///< none: no public source gives it (see not_given)
  std::map<std::string, std::string> source_of;  ///< field → source id ("stroke_mm" → "manual")
  std::vector<std::string> not_given;            ///< what the preset leaves out, and why
};

/// Reads and checks a preset file: unknown keys, a number without a source, a source id that is
/// not listed, a flange or hole that makes no sense: InputError with file:line:column.
GripperPreset load_gripper_preset(const std::filesystem::path& file);

/// Where presets are looked up by name: $FINGERFORGE_GRIPPERS (colon-separated), the source
/// tree's scenarios/grippers (a build run in place) and the installed share/fingerforge/grippers.
std::vector<std::filesystem::path> gripper_preset_dirs();
/// A preset by name ("robotiq-2f-85") or by path ("my-jaw.yaml"); InputError listing the
/// presets that exist when there is no such preset.
std::filesystem::path find_gripper_preset(const std::string& name_or_file);
/// Every preset found in gripper_preset_dirs(), by name.
std::map<std::string, std::filesystem::path> list_gripper_presets();

/// A URDF of the generic parallel gripper with this preset's stroke (split over the two
/// prismatic joints) and grip force (joint effort), in the frame convention of docs/frames.md.
std::string gripper_urdf(const GripperPreset& p, double force_N);

}  // namespace ff
