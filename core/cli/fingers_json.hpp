// fingers.json: what `fingers` and `design` write beside left.stl and right.stl.
#pragma once
#include <filesystem>

#include <nlohmann/json.hpp>

#include "fingerforge/finger_design.hpp"

namespace ff::cli {

nlohmann::json finger_pair_json(const GeneratedFingers& g, const Scenario& s);
/// Writes left.stl, right.stl and fingers.json into dir (each atomically); returns the JSON.
nlohmann::json write_finger_files(const GeneratedFingers& g, const Scenario& s, const std::filesystem::path& dir);

}  // namespace ff::cli
