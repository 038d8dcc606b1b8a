// One design evaluated: its evaluation and robustness sets simulated (in parallel, results
// independent of the thread count) and scored with every quality index.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "fingerforge/grasp.hpp"
#include "fingerforge/grasp_sets.hpp"
#include "fingerforge/quality.hpp"

namespace ff {

struct EvaluationSets {
  std::vector<Pose> evaluation, robustness;
  std::uint64_t seed = 0;
};
/// The scenario's sets: evaluation with `seed`, robustness with seed + 1 (empty when its size is 0).
EvaluationSets evaluation_sets(const Scenario& s, std::uint64_t seed);

struct Evaluation {
  QualityReport quality;
  std::vector<GraspRecord> evaluation, robustness;
  GraspRecord nominal;
  double wall_s = 0;
};

/// Simulates both sets with `sim` and computes the indices. `progress(done, total)` after each grasp.
Evaluation evaluate_design(const GraspSimulator& sim, const EvaluationSets& sets, int threads,
                           const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace ff
