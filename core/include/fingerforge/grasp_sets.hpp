// Grasp sets: the nominal grasp perturbed at random (evaluation and robustness sets) or offset
// along one axis at a time (the paper's Table 1 sweeps). Offsets live in the TCP frame and are
// composed on the nominal grasp: X_OT = X_OT_nominal · X_offset.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "fingerforge/pose.hpp"
#include "fingerforge/scenario.hpp"

namespace ff {

struct GraspSample {
  Pose X_OT;
  std::string axis;   ///< sweep axis ("" for random sets)
  double offset = 0;  ///< sweep offset in mm or deg
};

/// n grasps: position offset in [−σp, σp]³ and rotation vector in [−σa, σa]³ (uniform), or
/// normal with those standard deviations (gaussian). Deterministic in the seed.
std::vector<GraspSample> perturbed_grasps(const Pose& X_OT_nominal, const PerturbationSpec& spec, std::uint64_t seed);
/// Every sample of every sweep axis, in scenario order.
std::vector<GraspSample> sweep_grasps(const Pose& X_OT_nominal, const std::vector<SweepAxis>& sweeps);
/// Every k-th sample of each sweep axis, in order (its first, its (k+1)-th, …); k ≤ 1: all.
std::vector<GraspSample> every_kth_per_axis(const std::vector<GraspSample>& samples, int k);
/// Whether a TCP axis name is a rotation (thx, thy, thz: degrees at file boundaries) or a
/// translation (x, y, z: mm).
inline bool angular_axis(const std::string& axis) { return SweepAxis{axis}.angular(); }
inline std::string axis_unit(const std::string& axis) { return angular_axis(axis) ? "deg" : "mm"; }

}  // namespace ff
