// Engines compared on one grasp list (`fingerforge compare`): each engine runs the identical
// grasps on the same compiled model, judged by every alignment reading; per pair of engines,
// how often they agree, the confusion table of their outcomes, and how far apart the final
// object poses of the grasps both held lie. The command writes these; this is what they are.
#pragma once
#include <array>
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "fingerforge/alignment_readings.hpp"
#include "fingerforge/grasp.hpp"
#include "fingerforge/grasp_sets.hpp"
#include "fingerforge/physics_checks.hpp"

namespace ff {

/// One engine's run of the grasp list.
struct EngineRun {
  std::string name, contact_handling;
  std::vector<GraspRecord> records;              ///< in grasp order
  std::vector<std::vector<Outcome>> by_reading;  ///< [reading][grasp]
  std::vector<Rates> reading_rates;              ///< [reading]
  double wall_s = 0;                             ///< the nominal grasp and the batch
  std::vector<PhysicsCheck> checks;              ///< the engine's analytic checks (physics_checks.hpp)
};

/// Runs `grasps` on the engine plugin `name` (with `settings`, its own or none), after its
/// nominal grasp, and judges every record by each reading against that engine's nominal.
/// `progress` is called with the number of grasps done.
EngineRun run_on_engine(const std::string& name, std::shared_ptr<const GraspModel> model,
                        const std::map<std::string, std::string>& settings, const std::vector<Pose>& grasps, int threads,
                        const std::vector<AlignmentReading>& readings, const std::function<void(std::size_t)>& progress);

/// An outcome's row or column in a confusion table: success 0, misaligned 1, failure 2.
int outcome_index(Outcome o);
inline constexpr std::array<const char*, 3> kOutcomeNames = {"success", "misaligned", "failure"};

/// Two engines' runs of the same list, grasp by grasp.
struct EnginePair {
  std::size_t grasps = 0;
  int same = 0;                                    ///< grasps with the same outcome
  std::array<std::array<int, 3>, 3> confusion{};   ///< [outcome on a][outcome on b]
  std::vector<double> same_pct_by_reading;         ///< [reading]: % of grasps both read alike
  std::vector<double> pose_difference_mm, pose_difference_deg;  ///< per grasp both held, in grasp order
  double same_pct() const { return grasps ? 100.0 * same / static_cast<double>(grasps) : 0.0; }
};
EnginePair compare_pair(const EngineRun& a, const EngineRun& b);

/// The q-quantile of v by the nearest rank (0 for an empty v).
double quantile(std::vector<double> v, double q);

/// Success % in a window of ±half samples around each sample (clipped at the ends): one sweep's
/// outcomes in offset order, as the compare plot draws them.
std::vector<double> windowed_success_pct(const std::vector<Outcome>& outcomes, std::size_t half);

}  // namespace ff
