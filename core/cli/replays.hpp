// Grasp replays: a grasp simulated again with its trajectory recorded (every 10 steps: time,
// phase, every body's pose, the contacts on the object with their forces), as the versioned
// JSON that `simulate --record` writes and the HTML report plays (docs/report.md).
//
// A run records a bounded number of them, not every grasp: a trajectory is ~0.1–1 MB of JSON
// and a sweep has hundreds of grasps. Which ones: the nominal grasp, the best and the worst
// of the evaluation set, and per sweep axis one grasp of each outcome it has (the ones nearest
// the outcome boundaries). Any other grasp is recorded on demand: `fingerforge report DIR
// --replay AXIS=OFFSET`.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fingerforge/grasp.hpp"
#include "fingerforge/grasp_sets.hpp"
#include "session.hpp"

namespace ff::cli {

/// The trajectory file format's name and version (bumped when a field changes meaning).
inline constexpr const char* kTrajectoryFormat = "fingerforge-trajectory";
inline constexpr int kTrajectoryVersion = 2;

/// A grasp to replay: a file id (its name in replays/), a label for people, what grasp it is
/// ({"kind": "nominal" | "evaluation" | "sweep", "index", "axis", "offset"}) and its pose.
struct ReplayRequest {
  std::string id, label;
  nlohmann::json grasp;
  Pose X_OT = Pose::Identity();
};

/// Simulates one grasp with its trajectory and returns the trajectory JSON (format above).
nlohmann::json record_trajectory(const Session& session, const ReplayRequest& request, GraspRecord* record = nullptr);

/// Records every request (on the session's threads) into dir/<id>.json. Grasps replay the
/// batch run exactly (same engine, same world, same steps), so each file's record is the
/// run's record of that grasp.
void record_replays(const Session& session, const std::vector<ReplayRequest>& requests, const std::filesystem::path& dir);

/// The nominal grasp.
ReplayRequest nominal_replay(const Session& session);
/// The best (held, smallest pose error) and the worst (a failure: dropped before others, else
/// the largest pose error) grasp of an evaluation set.
std::vector<ReplayRequest> evaluation_replays(const std::vector<Pose>& grasps, const std::vector<GraspRecord>& records);
/// Per sweep axis, one grasp of each outcome: success farthest from the nominal, misaligned
/// and failure nearest to it. Ids "align-AXIS-K", K the grasp's row among its axis's rows.
std::vector<ReplayRequest> sweep_replays(const std::vector<GraspSample>& samples, const std::vector<GraspRecord>& records);
/// A pose as [x, y, z (mm), qw, qx, qy, qz], rounded as trajectory files keep it.
nlohmann::json pose7(const Pose& X);
/// "sweep x = 1.5 mm (failure, dropped)": a sweep grasp's replay label.
std::string sweep_label(const std::string& axis, double offset, const GraspRecord& r);
/// The id of the K-th grasp along `axis` in a sweep table.
std::string sweep_replay_id(const std::string& axis, std::size_t k);

}  // namespace ff::cli
