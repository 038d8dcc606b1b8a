// Outcome rates under each alignment reading (fingerforge/alignment_criterion.hpp), shared by the
// reports of `align`, `design` (its alignment run) and `compare`: a strict rate and the rate with
// the scenario's free axes side by side, and which TCP axis puts held grasps beyond the threshold.
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fingerforge/grasp_record.hpp"

namespace ff {

/// Counts of success / misaligned / failure.
struct Rates {
  int n = 0, s = 0, m = 0, f = 0;
  void add(Outcome o);
  double pct(int k) const { return n ? 100.0 * k / n : 0.0; }
  /// {grasps, success_pct, misaligned_pct, failure_pct}
  nlohmann::json json() const;
};

/// The rates of a list of outcomes.
Rates rates_of(const std::vector<Outcome>& outcomes);

/// "strict", "free axes (z)", "code weights, free axes (z)".
std::string reading_label(const AlignmentReading& r);

/// Each reading's outcome of each record: [reading][grasp].
std::vector<std::vector<Outcome>> outcomes_by_reading(const std::vector<GraspRecord>& records,
                                                      const std::optional<Pose>& X_TO_expected,
                                                      const std::vector<AlignmentReading>& readings);

/// Per TCP axis (kTcpAxes), how many held grasps that axis alone puts beyond the scenario
/// criterion's threshold (its error along or about that axis alone not aligned): where the
/// misalignment comes from.
struct BeyondByAxis {
  int held = 0;
  std::array<int, 6> beyond{};
  /// One held grasp, by its axis_errors.
  void add(const std::array<double, 6>& axis_errors, const AlignmentReading& criterion);
  /// Percent of the held grasps beyond on axis i.
  double pct(int i) const { return held ? 100.0 * beyond[i] / held : 0.0; }
  /// {held, x_pct, y_pct, …}
  nlohmann::json json() const;
};

}  // namespace ff
