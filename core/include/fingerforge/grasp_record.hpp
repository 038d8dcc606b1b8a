// What one simulated grasp yields, apart from the simulator that makes it: its outcome and
// reason, the final poses, the contacts at hold, its cost by phase; the body ids and phases of
// the protocol (docs/grasp.md) that records and trajectories refer to. Record files
// (record_io.hpp), batch runners and the quality indices need these, not the simulator.
#pragma once
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "fingerforge/alignment_criterion.hpp"
#include "fingerforge/sdk/engine.hpp"

namespace ff {

enum class Outcome { Success, Misaligned, Failure };
const char* to_string(Outcome o);

/// Failure sub-reasons (GraspRecord::reason starts with one of these).
namespace reason {
inline constexpr const char* kCollisionInitially = "collision-initially";
inline constexpr const char* kCollision = "collision";
inline constexpr const char* kMissed = "missed";
inline constexpr const char* kDropped = "dropped";
inline constexpr const char* kSimulation = "simulation";
}  // namespace reason

/// Body ids in every world the protocol builds (and in contacts and trajectories).
inline constexpr int kFixtureBody = 0, kObjectBody = 1, kBaseBody = 2, kLeftFingerBody = 3, kRightFingerBody = 4;

/// The protocol's phases, in order (grasp.cpp runs them; GraspRecord::phase_cost is indexed by them).
enum class GraspPhase { Place, Approach, Close, Lift, Hold };
inline constexpr int kGraspPhases = 5;
const char* to_string(GraspPhase p);

/// What one phase of a grasp cost: its steps and its wall time (stepping, contacts and checks).
struct PhaseCost {
  long steps = 0;
  double wall_ms = 0;
};

struct GraspRecord {
  Outcome outcome = Outcome::Failure;
  std::string reason;                ///< sub-reason for failures (and detail after ": ")
  Pose X_OT_grasp = Pose::Identity();  ///< the grasp that was simulated
  Pose X_TO_final = Pose::Identity();  ///< object in the TCP frame after the hold
  Pose X_WO_final = Pose::Identity();  ///< object in the world after the hold (frame of contacts_at_hold)
  double error_mm = 0, error_deg = 0;  ///< against the expected pose (held grasps), the scenario's free axes ignored
  double slip_m = 0;  ///< how far the object's point at the TCP moved in the TCP frame, rest → end of hold
  std::vector<Contact> contacts_at_hold;  ///< finger–object contacts of the hold's last step in which both fingers touched (within its last 20 ms; else of its last step)
  double sim_time_s = 0, wall_ms = 0;
  long steps = 0;
  /// Where wall_ms went, by phase (GraspPhase; place: the world reset and the initial-collision
  /// check). A timing for benchmarks: not written to record files, as no result depends on it.
  std::array<PhaseCost, kGraspPhases> phase_cost{};
  bool held() const { return outcome != Outcome::Failure; }
  std::string reason_class() const { return reason.substr(0, reason.find(':')); }
};

/// The outcome of a simulated grasp under an alignment reading (alignment_criterion.hpp): a
/// failure stays one; a held grasp is judged from its final pose against the expected one (none:
/// the nominal grasp failed, so misaligned).
Outcome outcome_under(const GraspRecord& r, const std::optional<Pose>& X_TO_expected, const AlignmentReading& reading);

/// One frame of a recorded trajectory (for --record).
struct TrajectoryFrame {
  double t_s = 0;
  std::string phase;
  std::vector<Pose> X_WB;  ///< every body, by id
  std::vector<Contact> contacts;
};
using FrameSink = std::function<void(const TrajectoryFrame&)>;

}  // namespace ff
