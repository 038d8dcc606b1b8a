#include "fingerforge/engine_comparison.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "fingerforge/registry.hpp"
#include "fingerforge/sdk/engine.hpp"

namespace ff {

EngineRun run_on_engine(const std::string& name, std::shared_ptr<const GraspModel> model,
                        const std::map<std::string, std::string>& settings, const std::vector<Pose>& grasps, int threads,
                        const std::vector<AlignmentReading>& readings, const std::function<void(std::size_t)>& progress) {
  auto engine = Registry::global().create<Engine>(name);
  const GraspSimulator sim(*engine, std::move(model), settings);
  EngineRun r;
  r.name = name;
  r.contact_handling = engine->contact_handling();
  const auto t0 = std::chrono::steady_clock::now();
  sim.nominal_record();
  r.records = sim.run_batch(grasps, threads, progress);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.by_reading = outcomes_by_reading(r.records, sim.expected_pose(), readings);
  for (const auto& outcomes : r.by_reading) r.reading_rates.push_back(rates_of(outcomes));
  r.checks = analytic_checks(*engine, settings, Registry::global().require(PluginKind::Engine, name).has("stiction"));
  return r;
}

int outcome_index(Outcome o) { return o == Outcome::Success ? 0 : o == Outcome::Misaligned ? 1 : 2; }

EnginePair compare_pair(const EngineRun& a, const EngineRun& b) {
  EnginePair p;
  p.grasps = std::min(a.records.size(), b.records.size());
  for (std::size_t i = 0; i < p.grasps; ++i) {
    const GraspRecord &ra = a.records[i], &rb = b.records[i];
    const int ia = outcome_index(ra.outcome), ib = outcome_index(rb.outcome);
    ++p.confusion[static_cast<std::size_t>(ia)][static_cast<std::size_t>(ib)];
    p.same += ia == ib;
    if (ra.held() && rb.held()) {
      const PoseDistance d = pose_distance(ra.X_TO_final, rb.X_TO_final);
      p.pose_difference_mm.push_back(d.linear_m * 1e3);
      p.pose_difference_deg.push_back(d.angular_rad * 180 / 3.14159265358979323846);
    }
  }
  for (std::size_t k = 0; k < std::min(a.by_reading.size(), b.by_reading.size()); ++k) {
    int n = 0;
    for (std::size_t i = 0; i < p.grasps; ++i) n += a.by_reading[k][i] == b.by_reading[k][i];
    p.same_pct_by_reading.push_back(p.grasps ? 100.0 * n / static_cast<double>(p.grasps) : 0.0);
  }
  return p;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(std::floor(q * (v.size() - 1) + 0.5)))];
}

std::vector<double> windowed_success_pct(const std::vector<Outcome>& outcomes, std::size_t half) {
  std::vector<double> out;
  for (std::size_t k = 0; k < outcomes.size(); ++k) {
    int n = 0, ok = 0;
    for (std::size_t q = k >= half ? k - half : 0; q <= std::min(outcomes.size() - 1, k + half); ++q, ++n)
      ok += outcomes[q] == Outcome::Success;
    out.push_back(100.0 * ok / n);
  }
  return out;
}

}  // namespace ff
