// A: the spread of the object's pose in the TCP frame over the held grasps, against the
// spread the perturbation would leave if the fingers did nothing.
#include <cmath>

#include "fingerforge/quality.hpp"
#include "fingerforge/units.hpp"

namespace ff {

Alignment alignment(const std::vector<Pose>& X_TO_held, const Pose& X_TO_expected, const PerturbationSpec& perturbation) {
  Alignment a;
  const std::size_t n = X_TO_held.size();
  if (n < 2) return a;  // no spread can be measured: no evidence of alignment
  // Position components directly; rotation as the rotation vector relative to the expected pose.
  Eigen::Matrix<double, 6, Eigen::Dynamic> v(6, static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    v.block<3, 1>(0, static_cast<Eigen::Index>(i)) = X_TO_held[i].translation();
    v.block<3, 1>(3, static_cast<Eigen::Index>(i)) = rotvec_from_rotation(X_TO_expected.linear().transpose() * X_TO_held[i].linear());
  }
  const Eigen::Matrix<double, 6, 1> mean = v.rowwise().mean();
  Eigen::Matrix<double, 6, 1> sd;
  for (int k = 0; k < 6; ++k) sd[k] = std::sqrt((v.row(k).array() - mean[k]).square().sum() / static_cast<double>(n - 1));
  const double s_p = sd.head<3>().mean(), s_a = sd.tail<3>().mean();
  const bool uniform = perturbation.distribution == "uniform";
  const double none_p = uniform ? 2 * perturbation.position_m / std::sqrt(12.0) : perturbation.position_m;
  const double none_a = uniform ? 2 * perturbation.angle_rad / std::sqrt(12.0) : perturbation.angle_rad;
  a.A_p = none_p > 0 ? std::max(0.0, 1 - s_p / none_p) : (s_p == 0 ? 1.0 : 0.0);
  a.A_a = none_a > 0 ? std::max(0.0, 1 - s_a / none_a) : (s_a == 0 ? 1.0 : 0.0);
  a.A = 0.5 * (a.A_p + a.A_a);
  a.spread_mm = s_p * units::kMToMm;
  a.spread_deg = s_a * units::kRadToDeg;
  return a;
}

}  // namespace ff
