// The rack that couples a parallel gripper's two fingers, as every engine models it, and where
// a finger is along its closing axis (C++17, header-only, for engine plugins). One closing
// degree of freedom: each finger's motor target is the common speed corrected by how far it is
// ahead of the other; and, because that feedback stops acting once both motors saturate
// against the object, a stiff spring-damper on q_L − q_R keeps fingers and object from
// drifting along the closing axis together.
#pragma once
#include "fingerforge/sdk/pose.hpp"

namespace ff {

/// A finger's pose placed q (m) from open along its closing axis, from its open pose: the left
/// finger closes along axis_W (the gripper's closing axis in the world), the right against it.
inline Pose finger_pose_closed_by(const Pose& X_WF_open, const Vec3& axis_W, bool left, double q) {
  Pose X = X_WF_open;
  X.translation() += (left ? axis_W : Vec3(-axis_W)) * q;
  return X;
}

struct RackDrive {
  double v_left = 0, v_right = 0;  ///< motor target speeds, m/s (≥ 0 closes)
  double force_N = 0;              ///< rack force, applied along the left finger's closing axis to both fingers
};

/// q: joint positions from open (m); qd: their rates (m/s).
inline RackDrive rack_drive(double speed, double gain, double stiffness, double damping, double qL, double qR, double qdL,
                            double qdR) {
  const double e = qL - qR;
  RackDrive d;
  d.v_left = speed - gain * e / 2;
  d.v_right = speed + gain * e / 2;
  d.force_N = -stiffness * e - damping * (qdL - qdR);
  return d;
}

}  // namespace ff
