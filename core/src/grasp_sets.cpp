#include "fingerforge/grasp_sets.hpp"

#include <cmath>
#include <map>
#include <random>

#include "fingerforge/grasp.hpp"
#include "fingerforge/units.hpp"

namespace ff {
namespace {

// Uniform doubles in [0, 1) from the 53 high bits: the same on every platform, unlike
// std::uniform_real_distribution whose algorithm the standard leaves open.
double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }
double gaussian(std::mt19937_64& rng) {  // Box–Muller, one value per call
  const double u1 = 1.0 - unit(rng), u2 = unit(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * 3.14159265358979323846 * u2);
}

}  // namespace

std::vector<GraspSample> perturbed_grasps(const Pose& X_OT_nominal, const PerturbationSpec& spec, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<GraspSample> out;
  out.reserve(static_cast<std::size_t>(spec.grasps));
  const bool uniform = spec.distribution != "gaussian";
  auto draw = [&](double sigma) { return uniform ? sigma * (2 * unit(rng) - 1) : sigma * gaussian(rng); };
  for (int i = 0; i < spec.grasps; ++i) {
    Vec3 p, w;
    for (int a = 0; a < 3; ++a) p[a] = draw(spec.position_m);
    for (int a = 0; a < 3; ++a) w[a] = draw(spec.angle_rad);
    out.push_back({X_OT_nominal * offset_pose(p, w), "", 0});
  }
  return out;
}

std::vector<GraspSample> sweep_grasps(const Pose& X_OT_nominal, const std::vector<SweepAxis>& sweeps) {
  std::vector<GraspSample> out;
  for (const SweepAxis& ax : sweeps) {
    const int n = ax.samples();
    const int a = (ax.axis.back() - 'x');
    for (int i = 0; i < n; ++i) {
      const double v = ax.value(i);
      Vec3 p = Vec3::Zero(), w = Vec3::Zero();
      (ax.angular() ? w : p)[a] = v;
      out.push_back({X_OT_nominal * offset_pose(p, w), ax.axis, v * (ax.angular() ? units::kRadToDeg : units::kMToMm)});
    }
  }
  return out;
}

std::vector<GraspSample> every_kth_per_axis(const std::vector<GraspSample>& samples, int k) {
  if (k <= 1) return samples;
  std::vector<GraspSample> kept;
  std::map<std::string, int> index;
  for (const GraspSample& g : samples)
    if (index[g.axis]++ % k == 0) kept.push_back(g);
  return kept;
}

}  // namespace ff
