// The gripper quality indices S C R A W T V and the objective Q (docs/quality.md, after the
// project brief's definitions). Each index lies in [0, 1], higher is better; each is computed by its own
// small function from grasp records or finger geometry, so that each can be tested alone.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "fingerforge/sdk/engine.hpp"
#include "fingerforge/grasp.hpp"
#include "fingerforge/mesh.hpp"
#include "fingerforge/scenario.hpp"

namespace ff {

/// Outcome counts of a set: by outcome and by failure sub-reason.
struct OutcomeCounts {
  int total = 0, success = 0, misaligned = 0, failure = 0, simulation = 0;
  std::map<std::string, int> by_reason;  ///< "success", "misaligned", "failure: dropped", …
  int held() const { return success + misaligned; }
  /// The denominator of S and R: simulation failures are excluded.
  int valid() const { return total - simulation; }
};
OutcomeCounts count_outcomes(const std::vector<GraspRecord>& records);

/// S (evaluation set) and R (robustness set): held / (grasps − simulation failures); `empty`
/// when the set has no valid grasp (R of no robustness set is 1, S of nothing is 0).
double held_fraction(const OutcomeCounts& c, double empty);
/// success / (grasps − simulation failures): the share of a set that ends aligned (0 when it
/// has no valid grasp).
double aligned_share(const OutcomeCounts& c);

/// C: distinct held grasps / distinct grasps, each list reduced on its own by a greedy
/// neighbourhood filter in (position, approach axis, rotation about it).
struct CoverageRadii {
  double position_m = 0.001, approach_rad = 0.2618, rotation_rad = 0.2618;
};
int distinct_grasps(const std::vector<Pose>& X_OT, const CoverageRadii& r);
double coverage(const std::vector<Pose>& grasps, const std::vector<bool>& held, const CoverageRadii& r);

/// A: how strongly the gripper forces one pose (see docs/quality.md). `X_TO_held` are the
/// object poses in the TCP frame of the held grasps, `X_TO_expected` the nominal result; the
/// spread that doing nothing would leave is 2σ/√12 for a uniform perturbation of half-width σ,
/// σ for a Gaussian one.
struct Alignment {
  double A = 0, A_p = 0, A_a = 0;
  double spread_mm = 0, spread_deg = 0;  ///< s_p, s_a
};
Alignment alignment(const std::vector<Pose>& X_TO_held, const Pose& X_TO_expected, const PerturbationSpec& perturbation);

/// W for one grasp: the Ferrari–Canny ε of its contacts (L1, convex hull in 6-D by Qhull).
/// Unit normal force per contact, friction cone with `edges` edges, torques about the centre
/// of mass divided by `torque_radius_m`. 0 when the hull does not contain the origin.
struct WrenchContact {
  Vec3 p_m;  ///< contact point relative to the centre of mass (object frame)
  Vec3 n;    ///< unit normal pushing into the object
};
double ferrari_canny(const std::vector<WrenchContact>& contacts, double mu, double torque_radius_m, int edges = 8);
/// The finger–object contacts of a record as WrenchContacts in the object frame.
std::vector<WrenchContact> wrench_contacts(const GraspRecord& r, const Vec3& p_Ocm);

/// T for one finger: the largest bending stress of the finger as a cantilever fixed at its
/// mount (z_F = mount_z), loaded by `force_N` along x_F at z_F = contact_z, from sections
/// sliced every `station_m`. See finger_stress_index for T itself.
struct Stress {
  double max_Pa = 0;
  double at_z_m = 0;
};
Stress finger_stress(const TriMesh& finger, double force_N, double contact_z_m, double station_m = 0.001);
/// Second moment of area about the y axis through the centroid, area and the extreme-fibre
/// distance of the section of `finger` at z_F = z (for tests and reports).
struct Section {
  double area_m2 = 0, I_m4 = 0, c_m = 0, centroid_x_m = 0;
};
Section section_at(const TriMesh& finger, double z);

/// The volume of both fingers (m³).
double finger_volume(const FingerPair& fingers);
/// V: 1 − (volume of both fingers) / limit, never below 0.
double volume_index(double finger_volume_m3, double volume_limit_m3);

/// The seven indices and Q, with what they were computed from.
struct QualityReport {
  std::map<std::string, double> index;  ///< S C R A W T V
  double Q = 0;
  double score = 0;  ///< what the design search maximizes (quality.objective; design_score)
  Alignment align;
  double aligned_fraction = 0;  ///< Eq. 2: success / held (evaluation set)
  double stress_left_Pa = 0, stress_right_Pa = 0;
  double volume_m3 = 0;
  OutcomeCounts evaluation, robustness;
  std::vector<std::string> warnings;  ///< e.g. more than 5 % simulation failures
};

/// Q = (∏ q_i^w_i)^(1/Σ w_i); indices with weight 0 drop out; a 0 index with weight > 0 gives 0.
double objective(const std::map<std::string, double>& index, const std::map<std::string, double>& weights);

/// What a design search maximizes (quality.objective). "paper": Q. "aligned": the aligned
/// fraction of the evaluation set led, Q only breaking ties: (success + Q/2) / (n + 1/2) over
/// the n grasps that did not fail in simulation, so one more aligned grasp (1 in the numerator)
/// always outweighs any difference of Q (at most 1/2 there). Both lie in [0, 1].
double design_score(const std::string& objective, double Q, int success, int valid_grasps);

/// All indices of one design from its simulated sets. The wrench hulls (a 6-D Qhull per held
/// grasp, as costly as simulating it) are computed on `threads` threads (0: all cores); the
/// result does not depend on the thread count.
QualityReport evaluate_quality(const Scenario& s, const GraspModel& model, const std::vector<GraspRecord>& evaluation,
                               const std::vector<GraspRecord>& robustness, const Pose& X_TO_expected, int threads = 0);

}  // namespace ff
