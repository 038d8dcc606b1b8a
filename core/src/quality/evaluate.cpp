// All indices of one design, from its simulated evaluation and robustness sets.
#include <sstream>

#include "../parallel.hpp"
#include "fingerforge/quality.hpp"

namespace ff {

double finger_volume(const FingerPair& fingers) { return signed_volume(fingers.left) + signed_volume(fingers.right); }

double volume_index(double finger_volume_m3, double volume_limit_m3) {
  return std::max(0.0, 1 - finger_volume_m3 / volume_limit_m3);
}

QualityReport evaluate_quality(const Scenario& s, const GraspModel& model, const std::vector<GraspRecord>& evaluation,
                               const std::vector<GraspRecord>& robustness, const Pose& X_TO_expected, int threads) {
  QualityReport q;
  q.evaluation = count_outcomes(evaluation);
  q.robustness = count_outcomes(robustness);
  q.index["S"] = held_fraction(q.evaluation, 0.0);
  q.index["R"] = robustness.empty() ? 1.0 : held_fraction(q.robustness, 0.0);

  std::vector<Pose> grasps, held_poses;
  std::vector<bool> held;
  std::vector<const GraspRecord*> held_records;
  double radius = 0;
  for (const Vec3& v : model.object.vertices) radius = std::max(radius, (v - model.object_mass.p_com).norm());
  for (const GraspRecord& r : evaluation) {
    if (r.outcome == Outcome::Failure && r.reason_class() == reason::kSimulation) continue;
    grasps.push_back(r.X_OT_grasp);
    held.push_back(r.held());
    if (!r.held()) continue;
    // the pose of a frame at the alignment reference point (the grasp point by default), so that A_p
    // is the spread of that point and not of wherever the mesh has its origin
    held_poses.push_back(r.X_TO_final * Eigen::Translation3d(s.alignment.p_OR));
    held_records.push_back(&r);
  }
  std::vector<double> eps(held_records.size(), 0.0);
  parallel_for_index(held_records.size(), threads, [&](std::size_t i) {
    eps[i] = ferrari_canny(wrench_contacts(*held_records[i], model.object_mass.p_com), s.material.mu_finger_object, radius);
  });
  double eps_sum = 0;
  for (double e : eps) eps_sum += e;  // in grasp order, whatever the threads did
  q.index["C"] = coverage(grasps, held, {s.quality.coverage_radius_m, s.quality.coverage_angle_rad, s.quality.coverage_angle_rad});
  q.align = alignment(held_poses, X_TO_expected * Eigen::Translation3d(s.alignment.p_OR), s.quality.evaluation);
  q.index["A"] = q.align.A;
  q.aligned_fraction = q.evaluation.held() > 0 ? static_cast<double>(q.evaluation.success) / q.evaluation.held() : 0.0;
  q.index["W"] = held_poses.empty() ? 0.0 : eps_sum / static_cast<double>(held_poses.size());

  const double contact_z = -s.fingers.tcp_depth_m;  // the grasp point lies tcp_depth behind the tips
  q.stress_left_Pa = finger_stress(model.fingers.left, s.gripper.force_N, contact_z).max_Pa;
  q.stress_right_Pa = finger_stress(model.fingers.right, s.gripper.force_N, contact_z).max_Pa;
  q.index["T"] = std::max(0.0, 1 - std::max(q.stress_left_Pa, q.stress_right_Pa) / s.quality.stress_limit_Pa);
  q.volume_m3 = finger_volume(model.fingers);
  q.index["V"] = volume_index(q.volume_m3, s.quality.volume_limit_m3);
  q.Q = objective(q.index, s.quality.weights);
  q.score = design_score(s.quality.objective, q.Q, q.evaluation.success, q.evaluation.valid());

  for (const OutcomeCounts* c : {&q.evaluation, &q.robustness})
    if (c->total > 0 && c->simulation > 0.05 * c->total) {
      std::ostringstream o;
      o << c->simulation << " of " << c->total << " grasps of the " << (c == &q.evaluation ? "evaluation" : "robustness")
        << " set failed in simulation (more than 5 %); they are excluded from S and R";
      q.warnings.push_back(o.str());
    }
  return q;
}

}  // namespace ff
