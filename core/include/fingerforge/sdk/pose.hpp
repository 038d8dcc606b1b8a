// Rigid poses, as plugins see them. Names follow the monogram convention: X_AB is the pose of
// frame B in frame A, p_AQ the position of point Q in A. Poses are Eigen isometries, in metres.
// Part of the plugin SDK (header-only; see sdk/plugin.hpp for what the SDK is).
#pragma once
#include <Eigen/Geometry>

namespace ff {

using Pose = Eigen::Isometry3d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

}  // namespace ff
