// S and R (held fractions), outcome counting, and the objective Q.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fingerforge/quality.hpp"

namespace ff {

OutcomeCounts count_outcomes(const std::vector<GraspRecord>& records) {
  OutcomeCounts c;
  for (const GraspRecord& r : records) {
    ++c.total;
    switch (r.outcome) {
      case Outcome::Success: ++c.success; break;
      case Outcome::Misaligned: ++c.misaligned; break;
      case Outcome::Failure:
        ++c.failure;
        if (r.reason_class() == reason::kSimulation) ++c.simulation;
        break;
    }
    ++c.by_reason[r.outcome == Outcome::Failure ? "failure: " + r.reason_class() : to_string(r.outcome)];
  }
  return c;
}

double held_fraction(const OutcomeCounts& c, double empty) {
  return c.valid() > 0 ? static_cast<double>(c.held()) / c.valid() : empty;
}

double objective(const std::map<std::string, double>& index, const std::map<std::string, double>& weights) {
  // In logarithms: Q = exp(Σ w_i ln q_i / Σ w_i); any weighted zero makes Q zero.
  double sum_w = 0, sum = 0;
  for (const auto& [name, w] : weights) {
    if (w <= 0) continue;
    const auto it = index.find(name);
    const double q = it == index.end() ? 0.0 : it->second;
    if (q <= 0) return 0.0;
    sum += w * std::log(q);
    sum_w += w;
  }
  return sum_w > 0 ? std::exp(sum / sum_w) : 0.0;
}

double aligned_share(const OutcomeCounts& c) { return c.valid() > 0 ? static_cast<double>(c.success) / c.valid() : 0.0; }

double design_score(const std::string& objective, double Q, int success, int valid_grasps) {
  if (objective == "paper") return Q;
  if (objective == "aligned") return (success + 0.5 * Q) / (std::max(0, valid_grasps) + 0.5);
  throw std::invalid_argument("design_score: unknown objective '" + objective + "'");
}

}  // namespace ff
