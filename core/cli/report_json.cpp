#include "report_json.hpp"

#include <cstdio>

#include "fingerforge/units.hpp"

namespace ff::cli {

nlohmann::json counts_json(const OutcomeCounts& c) {
  return {{"grasps", c.total},          {"success", c.success}, {"misaligned", c.misaligned}, {"failure", c.failure},
          {"simulation_failures", c.simulation}, {"by_reason", c.by_reason}};
}

nlohmann::json quality_json(const QualityReport& q, const Scenario& s) {
  return {{"indices", q.index},
          {"Q", q.Q},
          {"objective", s.quality.objective},
          {"score", q.score},
          {"aligned_share", aligned_share(q.evaluation)},
          {"held_share", held_fraction(q.evaluation, 0.0)},
          {"weights", s.quality.weights},
          {"evaluation", counts_json(q.evaluation)},
          {"robustness", counts_json(q.robustness)},
          {"alignment",
           {{"A_p", q.align.A_p}, {"A_a", q.align.A_a}, {"spread_mm", q.align.spread_mm}, {"spread_deg", q.align.spread_deg},
            {"aligned_fraction", q.aligned_fraction}}},
          {"stress_mpa", {{"left", q.stress_left_Pa * 1e-6}, {"right", q.stress_right_Pa * 1e-6},
                          {"limit", s.quality.stress_limit_Pa * 1e-6}}},
          {"finger_volume_mm3", q.volume_m3 * 1e9},
          {"warnings", q.warnings}};
}

nlohmann::json capture_json(const CaptureAnalysis& c) {
  nlohmann::json axes = nlohmann::json::array();
  for (const AxisCapture& a : c.axes) {
    const double unit = a.angular ? units::kRadToDeg : units::kMToMm;
    axes.push_back({{"axis", a.axis},
                    {"unit", a.angular ? "deg" : "mm"},
                    {"correctable", a.correctable},
                    {"reach_minus", a.reach_minus * unit},
                    {"reach_plus", a.reach_plus * unit},
                    {"scanned", a.scanned * unit},
                    {"reason", a.reason}});
  }
  return axes;
}

void print_capture(const CaptureAnalysis& c) {
  std::printf("  what these fingers correct (geometry at the nominal grasp):\n");
  for (const std::string& l : capture_lines(c)) std::printf("    %s\n", l.c_str());
}

void print_quality(const QualityReport& q) {
  std::printf("  S %.3f  C %.3f  R %.3f  A %.3f  W %.4f  T %.3f  V %.3f   Q = %.4f\n", q.index.at("S"), q.index.at("C"),
              q.index.at("R"), q.index.at("A"), q.index.at("W"), q.index.at("T"), q.index.at("V"), q.Q);
  std::printf("  evaluation: %d grasps, %d success, %d misaligned, %d failure (%d simulation)\n", q.evaluation.total,
              q.evaluation.success, q.evaluation.misaligned, q.evaluation.failure, q.evaluation.simulation);
  std::printf("  aligned: %.0f %% of the evaluation set; held: %.0f %%\n", 100 * aligned_share(q.evaluation),
              100 * held_fraction(q.evaluation, 0.0));
  for (const auto& [k, n] : q.evaluation.by_reason)
    if (k.rfind("failure", 0) == 0) std::printf("    %-24s %d\n", k.c_str(), n);
  if (q.robustness.total > 0)
    std::printf("  robustness: %d grasps, %d held\n", q.robustness.total, q.robustness.held());
  for (const std::string& w : q.warnings) std::printf("  WARNING: %s\n", w.c_str());
}

}  // namespace ff::cli
