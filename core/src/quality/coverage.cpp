// C: how many distinct approaches succeed, by a greedy neighbourhood filter.
#include <algorithm>
#include <cmath>

#include "fingerforge/quality.hpp"

namespace ff {
namespace {

// Two grasps are neighbours when their TCP positions are within the position radius on every
// axis, their approach axes (z_T) within the approach radius, and their rotations about the
// approach axis (x_T projected onto the plane normal to it) within the rotation radius.
bool neighbours(const Pose& a, const Pose& b, const CoverageRadii& r) {
  const Vec3 d = a.translation() - b.translation();
  if (d.cwiseAbs().maxCoeff() > r.position_m) return false;
  const Vec3 za = a.linear().col(2), zb = b.linear().col(2);
  if (std::acos(std::clamp(za.dot(zb), -1.0, 1.0)) > r.approach_rad) return false;
  Vec3 xb = b.linear().col(0);
  xb -= za * za.dot(xb);
  if (xb.norm() < 1e-9) return true;
  xb.normalize();
  const Vec3 xa = a.linear().col(0);
  const double angle = std::atan2(xa.cross(xb).dot(za), xa.dot(xb));
  return std::abs(angle) <= r.rotation_rad;
}

}  // namespace

int distinct_grasps(const std::vector<Pose>& X_OT, const CoverageRadii& r) {
  std::vector<bool> suppressed(X_OT.size(), false);
  int kept = 0;
  for (std::size_t i = 0; i < X_OT.size(); ++i) {
    if (suppressed[i]) continue;
    ++kept;
    for (std::size_t j = i + 1; j < X_OT.size(); ++j)
      if (!suppressed[j] && neighbours(X_OT[i], X_OT[j], r)) suppressed[j] = true;
  }
  return kept;
}

double coverage(const std::vector<Pose>& grasps, const std::vector<bool>& held, const CoverageRadii& r) {
  std::vector<Pose> held_grasps;
  for (std::size_t i = 0; i < grasps.size(); ++i)
    if (held[i]) held_grasps.push_back(grasps[i]);
  const int all = distinct_grasps(grasps, r);
  return all > 0 ? static_cast<double>(distinct_grasps(held_grasps, r)) / all : 0.0;
}

}  // namespace ff
