#include "fingerforge/evaluation.hpp"

#include <chrono>

namespace ff {

EvaluationSets evaluation_sets(const Scenario& s, std::uint64_t seed) {
  EvaluationSets sets;
  sets.seed = seed;
  for (const auto& g : perturbed_grasps(s.X_OT_nominal, s.quality.evaluation, seed)) sets.evaluation.push_back(g.X_OT);
  if (s.quality.robustness.grasps > 0)
    for (const auto& g : perturbed_grasps(s.X_OT_nominal, s.quality.robustness, seed + 1)) sets.robustness.push_back(g.X_OT);
  return sets;
}

Evaluation evaluate_design(const GraspSimulator& sim, const EvaluationSets& sets, int threads,
                           const std::function<void(std::size_t, std::size_t)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  Evaluation e;
  const std::size_t total = sets.evaluation.size() + sets.robustness.size();
  std::vector<Pose> all = sets.evaluation;
  all.insert(all.end(), sets.robustness.begin(), sets.robustness.end());
  std::vector<GraspRecord> records =
      sim.run_batch(all, threads, progress ? std::function<void(std::size_t)>([&](std::size_t d) { progress(d, total); })
                                           : std::function<void(std::size_t)>());
  e.nominal = sim.nominal_record();  // run within the batch (GraspSimulator::run_batch)
  e.evaluation.assign(records.begin(), records.begin() + static_cast<long>(sets.evaluation.size()));
  e.robustness.assign(records.begin() + static_cast<long>(sets.evaluation.size()), records.end());
  e.quality = evaluate_quality(sim.model().scenario, sim.model(), e.evaluation, e.robustness, e.nominal.X_TO_final, threads);
  e.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return e;
}

}  // namespace ff
