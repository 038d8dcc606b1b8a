#include "fingerforge/pose.hpp"

#include <algorithm>
#include <cmath>

namespace ff {

Pose make_pose(const Vec3& p, const Vec3& rpy) {
  Pose X = Pose::Identity();
  X.linear() = (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
                   .toRotationMatrix();
  X.translation() = p;
  return X;
}

Mat3 rotation_from_rotvec(const Vec3& w) {
  const double angle = w.norm();
  if (angle < 1e-15) return Mat3::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

Vec3 rotvec_from_rotation(const Mat3& R) {
  Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

Vec3 rpy_from_rotation(const Mat3& R) {
  // R = Rz(y) Ry(p) Rx(r); guard the asin argument against rounding just outside [-1, 1].
  const double sp = std::clamp(-R(2, 0), -1.0, 1.0);
  const double pitch = std::asin(sp);
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return {roll, pitch, yaw};
}

PoseDistance pose_distance(const Pose& a, const Pose& b) {
  PoseDistance d;
  d.linear_m = (a.translation() - b.translation()).norm();
  const Mat3 dR = a.linear().transpose() * b.linear();
  const double c = std::clamp((dR.trace() - 1.0) / 2.0, -1.0, 1.0);
  d.angular_rad = std::acos(c);
  return d;
}

}  // namespace ff
