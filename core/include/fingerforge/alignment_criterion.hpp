// What "aligned" means: the paper's Eq. 2 with the task's free axes.
//
// A held grasp is aligned when the object's pose in the TCP frame after the hold is close to the
// nominal grasp's: max(d_ang · w_ang, d_lin · w_lin) < ε (paper Eq. 2, d_lin in mm, d_ang in
// degrees). d_lin is measured at a reference point of the object, by default the grasp point
// (the object's point at the TCP of the nominal grasp), not at the mesh's origin: where a CAD
// file puts its origin is arbitrary, and 50 mm from the grasp (the heatshield's end) a 2° turn
// alone moves the origin 1.7 mm, beyond the 1 mm of Eq. 2. At the grasp point, a grasp the
// fingers did not correct at all keeps exactly the perturbation's offset, which is what the A
// index compares against.
//
// Some directions no parallel gripper can correct, or the task does not care about (a sheet part
// may sit anywhere along a slot that runs across it): the scenario lists them as free TCP-frame
// axes (`alignment.free`), and the test then ignores them:
//
// - translation along a free axis: d_lin is the distance of the reference point from the line
//   (or plane) through its expected position along the free axes;
// - one free rotation axis a: d_ang is the angle between the object's a-axis and a (the swing
//   of the rotation, its twist about a ignored);
// - two free rotation axes: d_ang is the rotation about the third axis alone (the twist about it);
// - all three free: d_ang = 0.
//
// Every alignment report gives several readings side by side (AlignmentReading): strict (all six
// axes, the scenario's weights), the scenario's free axes, and the weights of the paper's group's
// public code (1/° and 1/mm, ≤ ε), so a rate can be read against either.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "fingerforge/pose.hpp"
#include "fingerforge/sdk/scenario.hpp"  // FreeAxes, AlignmentSpec, kTcpAxes

namespace ff {

struct AlignmentError {
  double mm = 0;   ///< d_lin
  double deg = 0;  ///< d_ang
};

/// The error of a final object pose against the expected one, both in the TCP frame, with the
/// free axes ignored (rules above).
/// p_OR: the reference point in the object frame (AlignmentSpec::p_OR).
AlignmentError alignment_error(const Pose& X_TO_expected, const Pose& X_TO_final, const FreeAxes& free,
                               const Vec3& p_OR = Vec3::Zero());

/// Per TCP axis: |Δp| along x, y, z (mm) and the rotation about x, y, z (deg, the twist of the
/// rotation about that axis) of the final pose against the expected one.
std::array<double, 6> axis_errors(const Pose& X_TO_expected, const Pose& X_TO_final, const Vec3& p_OR = Vec3::Zero());

/// One way of deciding "aligned".
struct AlignmentReading {
  std::string name;  ///< "strict" (no free axes), "free" (free axes), "code" (the public code's weights)
  FreeAxes free;
  double w_lin = 1.0;   ///< per mm
  double w_ang = 0.25;  ///< per degree
  double epsilon = 1.0;
  bool inclusive = false;  ///< ≤ ε (the public code) instead of < ε (the paper)
  Vec3 p_OR = Vec3::Zero();  ///< where d_lin is measured, object frame (m)
  bool aligned(const AlignmentError& e) const;
  AlignmentError error(const Pose& X_TO_expected, const Pose& X_TO_final) const {
    return alignment_error(X_TO_expected, X_TO_final, free, p_OR);
  }
  bool aligned(const Pose& X_TO_expected, const Pose& X_TO_final) const { return aligned(error(X_TO_expected, X_TO_final)); }
};

/// The reading that decides a grasp's outcome: the scenario's free axes with its weights.
AlignmentReading alignment_criterion(const AlignmentSpec& spec);
/// The readings every alignment report shows: "strict" (no free axes), "free" (the scenario's
/// free axes; only when it has some), "code" (the free axes, 1/mm and 1/°, ≤ ε).
std::vector<AlignmentReading> alignment_readings(const AlignmentSpec& spec);

}  // namespace ff
