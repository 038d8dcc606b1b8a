// The HTML report of a run: DIR/report/index.html, opened from the file system with no server
// and no network (docs/report.md). It is built from the run's own files only — the command's
// JSON and CSV outputs, DIR/source.json (how the run was started), DIR/scene/ (every body's
// mesh in its own frame) and DIR/replays/ (recorded grasp trajectories) — so that
// `fingerforge report DIR` rebuilds it, and `--replay AXIS=OFFSET` adds a grasp to it.
#pragma once
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "session.hpp"

namespace ff::cli {

/// Format and version of source.json and of report-data.js (bumped when a field changes meaning).
inline constexpr int kReportVersion = 1;

/// Writes DIR/source.json (kind: design | evaluate | align | compare; the session options that
/// rebuild the run's fingers; build, date, wall time) and DIR/scene/ (object, fixture, gripper
/// base and fingers as STL in their body frames, scene.json with the start poses). `fingers_file`
/// names the finger STL files relative to DIR when the run wrote them itself (design), else "".
void write_report_sources(const std::filesystem::path& dir, const std::string& kind, const SessionOptions& options,
                          const Session& session, double wall_s, bool fingers_in_dir = false);

/// Builds DIR/report/ (index.html, report-data.js, the bundled viewer) from DIR's files,
/// atomically (a temporary folder renamed into place). Returns the path of index.html.
/// InputError when DIR is not a run's folder; RuntimeError when the viewer was not built.
std::filesystem::path build_report(const std::filesystem::path& dir);

/// For a command at its end: builds the report and prints its path (stdout, or the log when
/// stdout carries JSON). A report that cannot be built is a warning, not a failed run: the
/// run's results are written by then.
void finish_report(const std::filesystem::path& dir, bool stdout_is_json);

}  // namespace ff::cli
