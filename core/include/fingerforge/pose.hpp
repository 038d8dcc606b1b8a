// Rigid poses: the conversions core uses (the types are the SDK's, sdk/pose.hpp). Names follow the monogram convention: X_AB is the pose of frame B in frame A,
// p_AQ the position of point Q in A. Poses are Eigen isometries, in metres.
#pragma once
#include "fingerforge/sdk/pose.hpp"

namespace ff {

/// Pose from a translation (m) and roll-pitch-yaw angles (rad), R = Rz(yaw)·Ry(pitch)·Rx(roll).
Pose make_pose(const Vec3& p, const Vec3& rpy_rad);

/// Rotation from a rotation vector (axis·angle, rad).
Mat3 rotation_from_rotvec(const Vec3& w);
/// Rotation vector (axis·angle, rad) of a rotation.
Vec3 rotvec_from_rotation(const Mat3& R);
/// Roll-pitch-yaw (rad) of a rotation, inverse of make_pose's convention.
Vec3 rpy_from_rotation(const Mat3& R);

/// Distance between two poses: translation distance (m) and rotation angle (rad).
struct PoseDistance {
  double linear_m = 0;
  double angular_rad = 0;
};
PoseDistance pose_distance(const Pose& a, const Pose& b);

}  // namespace ff
