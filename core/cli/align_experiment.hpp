// The alignment experiment (sweeps → grasps.csv, summary.json, table.md, alignment.svg), shared
// by `align` and by `design`, which runs it on its best fingers.
#pragma once
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "session.hpp"

namespace ff::cli {

struct AlignmentRun {
  nlohmann::json summary;
  std::string table;  ///< Table-4-style markdown
  std::string png;    ///< path of the PNG beside the SVG, or ""
};

/// Runs the scenario's sweeps (only `axes_csv`, e.g. "x,thz", when not empty; every K-th
/// sample) with the session's fingers and engine, and writes the files into `dir`; records the
/// replays of a few grasps per axis (replays.hpp) into `replays_dir`.
AlignmentRun alignment_experiment(Session& session, const std::string& axes_csv, int every, const std::filesystem::path& dir,
                                  const std::filesystem::path& replays_dir);

}  // namespace ff::cli
