#include "alignment_readings.hpp"

namespace ff::cli {

void Rates::add(Outcome o) {
  ++n;
  (o == Outcome::Success ? s : o == Outcome::Misaligned ? m : f)++;
}

nlohmann::json Rates::json() const {
  return {{"grasps", n}, {"success_pct", pct(s)}, {"misaligned_pct", pct(m)}, {"failure_pct", pct(f)}};
}

std::string reading_label(const AlignmentReading& r) {
  const std::string axes = r.free.any() ? "free axes (" + r.free.text() + ")" : "";
  const bool code = r.name == "code" || (r.name == "scenario" && r.inclusive);
  if (code) return "code weights" + (axes.empty() ? std::string() : ", " + axes);
  return axes.empty() ? "strict" : axes;
}

std::vector<std::vector<Outcome>> outcomes_by_reading(const std::vector<GraspRecord>& records,
                                                      const std::optional<Pose>& X_TO_expected,
                                                      const std::vector<AlignmentReading>& readings) {
  std::vector<std::vector<Outcome>> out(readings.size());
  for (std::size_t k = 0; k < readings.size(); ++k)
    for (const GraspRecord& r : records) out[k].push_back(outcome_under(r, X_TO_expected, readings[k]));
  return out;
}

void BeyondByAxis::add(const GraspRecord& r, const std::optional<Pose>& X_TO_expected, const AlignmentReading& criterion) {
  if (!r.held() || !X_TO_expected) return;
  ++held;
  const std::array<double, 6> e = axis_errors(*X_TO_expected, r.X_TO_final, criterion.p_OR);
  for (int i = 0; i < 6; ++i) {
    const double weighted = e[i] * (i < 3 ? criterion.w_lin : criterion.w_ang);
    if (criterion.inclusive ? weighted > criterion.epsilon : weighted >= criterion.epsilon) ++beyond[i];
  }
}

nlohmann::json BeyondByAxis::json() const {
  nlohmann::json j{{"held", held}};
  for (int i = 0; i < 6; ++i) j[std::string(kTcpAxes[i]) + "_pct"] = held ? 100.0 * beyond[i] / held : 0.0;
  return j;
}

}  // namespace ff::cli
