#include "fingerforge/alignment_readings.hpp"

namespace ff {

void Rates::add(Outcome o) {
  ++n;
  (o == Outcome::Success ? s : o == Outcome::Misaligned ? m : f)++;
}

nlohmann::json Rates::json() const {
  return {{"grasps", n}, {"success_pct", pct(s)}, {"misaligned_pct", pct(m)}, {"failure_pct", pct(f)}};
}

std::string reading_label(const AlignmentReading& r) {
  const std::string axes = r.free.any() ? "free axes (" + r.free.text() + ")" : "";
  if (r.name == "code") return "code weights" + (axes.empty() ? std::string() : ", " + axes);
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

Rates rates_of(const std::vector<Outcome>& outcomes) {
  Rates r;
  for (Outcome o : outcomes) r.add(o);
  return r;
}

void BeyondByAxis::add(const std::array<double, 6>& e, const AlignmentReading& criterion) {
  ++held;
  for (int i = 0; i < 6; ++i) {
    // that axis's error alone, judged by the criterion itself
    const AlignmentError alone = i < 3 ? AlignmentError{e[i], 0} : AlignmentError{0, e[i]};
    if (!criterion.aligned(alone)) ++beyond[i];
  }
}

nlohmann::json BeyondByAxis::json() const {
  nlohmann::json j{{"held", held}};
  for (int i = 0; i < 6; ++i) j[std::string(kTcpAxes[i]) + "_pct"] = pct(i);
  return j;
}

}  // namespace ff
