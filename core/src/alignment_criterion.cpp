#include "fingerforge/alignment_criterion.hpp"

#include <algorithm>
#include <cmath>

#include "fingerforge/units.hpp"

namespace ff {
namespace {

// The rotation of the final pose against the expected one, in the TCP frame (so that its axes
// are the TCP axes): R_final · R_expectedᵀ, as a unit quaternion with w ≥ 0.
Eigen::Quaterniond tcp_rotation(const Pose& X_TO_expected, const Pose& X_TO_final) {
  Eigen::Quaterniond q(Mat3(X_TO_final.linear() * X_TO_expected.linear().transpose()));
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return q;
}

// The angle of the twist of q about unit axis a (swing–twist decomposition), in [0, π].
double twist_angle(const Eigen::Quaterniond& q, const Vec3& a) {
  return 2.0 * std::atan2(std::abs(q.vec().dot(a)), q.w());
}

}  // namespace

AlignmentError alignment_error(const Pose& X_TO_expected, const Pose& X_TO_final, const FreeAxes& free, const Vec3& p_OR) {
  AlignmentError e;
  Vec3 dp_T = X_TO_final * p_OR - X_TO_expected * p_OR;
  for (int i = 0; i < 3; ++i)
    if (free.axis[i]) dp_T[i] = 0;
  e.mm = dp_T.norm() * units::kMToMm;

  const Eigen::Quaterniond q = tcp_rotation(X_TO_expected, X_TO_final);
  int n_free = 0, a_free = -1, a_fixed = -1;
  for (int i = 0; i < 3; ++i) {
    if (free.axis[3 + i]) {
      ++n_free;
      a_free = i;
    } else {
      a_fixed = i;
    }
  }
  double rad = 0;
  if (n_free == 0) {
    rad = 2.0 * std::atan2(q.vec().norm(), q.w());
  } else if (n_free == 1) {
    // the swing: how far the free axis itself has turned, whatever the turn about it
    const Vec3 a = Vec3::Unit(a_free);
    rad = std::acos(std::clamp(a.dot(q * a), -1.0, 1.0));
  } else if (n_free == 2) {
    rad = twist_angle(q, Vec3::Unit(a_fixed));  // only the turn about the one axis that counts
  }
  e.deg = rad * units::kRadToDeg;
  return e;
}

std::array<double, 6> axis_errors(const Pose& X_TO_expected, const Pose& X_TO_final, const Vec3& p_OR) {
  std::array<double, 6> e{};
  const Vec3 dp_T = X_TO_final * p_OR - X_TO_expected * p_OR;
  const Eigen::Quaterniond q = tcp_rotation(X_TO_expected, X_TO_final);
  for (int i = 0; i < 3; ++i) {
    e[i] = std::abs(dp_T[i]) * units::kMToMm;
    e[3 + i] = twist_angle(q, Vec3::Unit(i)) * units::kRadToDeg;
  }
  return e;
}

bool AlignmentReading::aligned(const AlignmentError& e) const {
  const double d = std::max(e.deg * w_ang, e.mm * w_lin);
  return inclusive ? d <= epsilon : d < epsilon;
}

AlignmentReading alignment_criterion(const AlignmentSpec& spec) {
  // named as the reading of alignment_readings() it equals
  if (spec.weights == "code") return {"code", spec.free, 1.0, 1.0, spec.epsilon, true, spec.p_OR};
  return {spec.free.any() ? "free" : "strict", spec.free, spec.w_lin, spec.w_ang, spec.epsilon, false, spec.p_OR};
}

std::vector<AlignmentReading> alignment_readings(const AlignmentSpec& spec) {
  const AlignmentReading c = alignment_criterion(spec);
  std::vector<AlignmentReading> r{{"strict", FreeAxes{}, c.w_lin, c.w_ang, spec.epsilon, c.inclusive, spec.p_OR}};
  if (spec.free.any()) r.push_back({"free", spec.free, c.w_lin, c.w_ang, spec.epsilon, c.inclusive, spec.p_OR});
  r.push_back({"code", spec.free, 1.0, 1.0, spec.epsilon, true, spec.p_OR});
  return r;
}

}  // namespace ff
