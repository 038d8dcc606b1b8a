// The capture analysis (capture.hpp): closure against offset, from core's distance fields.
#include "fingerforge/capture.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "fingerforge/solid_field.hpp"
#include "fingerforge/units.hpp"

namespace ff {
namespace {

using units::kMToMm;
using units::kRadToDeg;

constexpr double kInf = std::numeric_limits<double>::infinity();
const char* const kAxes[6] = {"x", "y", "z", "thx", "thy", "thz"};

std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0) {
  char buf[300];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}

class Closer {
 public:
  Closer(const GraspModel& m, const CaptureSettings& cs) : m_(m), cs_(cs) {
    X_WO_ = m.scenario.object.X_WO;
    travel_max_ = m.scenario.gripper.stroke_m / 2;
  }

  /// The grasp offset along axis i by d (m or rad), in the TCP frame as the sweeps apply it.
  static Pose offset(int i, double d) {
    Vec3 p = Vec3::Zero(), w = Vec3::Zero();
    (i < 3 ? p : w)[i % 3] = d;
    return offset_pose(p, w);
  }
  Pose X_WT(const Pose& off) const { return X_WO_ * m_.scenario.X_OT_nominal * off; }

  /// Travel from open at which one finger alone first touches the part (inf: never within the
  /// stroke; 0: the open finger already overlaps it). `hint`: where to start looking.
  double gap(bool left, const Pose& X_WT, double hint) const {
    const SolidField& f = left ? *m_.left_field : *m_.right_field;
    const Pose X_TF = left ? m_.X_TFl_open : m_.X_TFr_open;
    auto touches = [&](double t) {
      Pose X_FFt = Pose::Identity();
      X_FFt.translation() = Vec3(t, 0, 0);
      return max_penetration(f, X_WT * X_TF * X_FFt, *m_.object_field, X_WO_) > cs_.touch_m;
    };
    if (touches(0)) return 0;
    const double coarse = 0.0005;
    double lo = std::clamp(std::isfinite(hint) ? hint - 0.003 : 0.0, 0.0, travel_max_);
    if (lo > 0 && touches(lo)) lo = 0;  // a jump towards the part larger than the margin: from open
    double hi = lo;
    while (true) {
      hi = std::min(lo + coarse, travel_max_);
      if (touches(hi)) break;
      if (hi >= travel_max_) return kInf;
      lo = hi;
    }
    for (int k = 0; k < 12; ++k) {
      const double mid = 0.5 * (lo + hi);
      (touches(mid) ? hi : lo) = mid;
    }
    return hi;
  }

  /// Both fingers: the closure C (sum of the two travels) at this offset.
  double closure(const Pose& off, double hint_l, double hint_r, double* gl, double* gr) const {
    const Pose X = X_WT(off);
    *gl = gap(true, X, hint_l);
    *gr = gap(false, X, hint_r);
    return *gl + *gr;
  }

 private:
  const GraspModel& m_;
  const CaptureSettings& cs_;
  Pose X_WO_;
  double travel_max_ = 0;
};

double scan_range(const Scenario& s, int i) {
  double r = i < 3 ? s.quality.evaluation.position_m : s.quality.evaluation.angle_rad;
  for (const SweepAxis& a : s.sweeps)
    if (a.axis == kAxes[i]) r = std::max(r, std::max(std::abs(a.min), std::abs(a.max)));
  return r;
}

}  // namespace

CaptureAnalysis analyze_capture(const GraspModel& m, const CaptureSettings& cs) {
  const Scenario& s = m.scenario;
  const Closer closer(m, cs);
  const double mu = s.material.mu_finger_object;
  const double tol_lin = s.alignment.epsilon / std::max(1e-9, s.alignment.w_lin) / kMToMm;        // m
  const double tol_ang = s.alignment.epsilon / std::max(1e-9, s.alignment.w_ang) / kRadToDeg;      // rad
  double gl0 = 0, gr0 = 0;
  const double C0 = closer.closure(Pose::Identity(), kInf, kInf, &gl0, &gr0);
  // the pads' lever about the rotation axes: half their separation at closure (thy, thz) and
  // two thirds of the narrower face's half-width (thx: a patch's torsional friction)
  const double gap_open = s.gripper.closed_gap_m + s.gripper.stroke_m;
  const double half_sep = std::max(0.0, 0.5 * (gap_open - C0));
  const double half_width = 0.5 * std::min(bounding_box(m.fingers.left).size().y(), bounding_box(m.fingers.right).size().y());
  const double lever[3] = {2.0 / 3.0 * half_width, half_sep, half_sep};

  CaptureAnalysis out;
  for (int i = 0; i < 6; ++i) {
    AxisCapture& a = out.axes[i];
    a.axis = kAxes[i];
    a.angular = i >= 3;
    a.scanned = scan_range(s, i);
    if (!std::isfinite(C0)) {
      a.reason = "at the nominal grasp a finger closes on nothing";
      continue;
    }
    const double step = a.angular ? cs.step_rad : cs.step_m;
    const double unit = a.angular ? kRadToDeg : kMToMm;
    auto amount = [&](double v) { return fmt(a.angular ? "%.1f deg" : "%.2f mm", v); };
    const int K = std::max(1, static_cast<int>(std::ceil(a.scanned / step - 1e-9)));
    std::string why[2];
    for (int side = 0; side < 2; ++side) {
      const double sign = side == 0 ? -1.0 : 1.0;
      double reach = 0;
      if (i == 0) {
        // Along the closing axis the coupled fingers centre the part themselves, as far as the
        // open finger on that side clears it (beyond, it starts inside the part).
        const double room = side == 0 ? gl0 : gr0;
        reach = std::min(a.scanned, std::floor(room / step + 1e-9) * step);  // in whole scan steps, as the other axes
        if (room < a.scanned) why[side] = "beyond " + amount(room * unit) + " the open finger starts inside the part";
      } else {
        const double threshold = 2 * mu * (a.angular ? lever[i - 3] : 1.0);  // dC per unit offset that beats friction
        const double play = a.angular ? tol_ang : tol_lin;
        double prev_C = C0, hl = gl0, hr = gr0, best_r = 0;
        bool pushing = false, flat = true;
        for (int k = 1; k <= K; ++k) {
          const double d = sign * k * step;
          double gl = 0, gr = 0;
          const double C = closer.closure(Closer::offset(i, d), hl, hr, &gl, &gr);
          hl = gl;
          hr = gr;
          const double r = (prev_C - C) / step;  // closure gained per unit of the way back
          prev_C = C;
          if (!std::isfinite(C)) {
            why[side] = "beyond " + amount((k - 1) * step * unit) + " a finger misses the part";
            break;
          }
          if (gl == 0 || gr == 0) {
            why[side] = "beyond " + amount((k - 1) * step * unit) + " the open finger starts inside the part";
            break;
          }
          if (std::abs(r) > 1e-3) flat = false;
          best_r = std::max(best_r, r);
          const bool pushed = r > threshold;
          if (pushed) {
            pushing = true;
            reach = k * step;
          } else if (pushing || k * step > play) {
            // the end of the slopes (or none within the alignment tolerance)
            if (!pushing) {
              // closure per mm (or per degree) of the way back, against what friction needs
              const double per = a.angular ? kMToMm / kRadToDeg : 1.0;
              why[side] = flat ? "no slope under the fingers: the closure does not change with the offset"
                               : fmt(a.angular ? "slopes too shallow for friction: %.3f mm of closure per deg against the %.3f needed (2 mu r)"
                                               : "slopes too shallow for friction: %.2f mm of closure per mm against the %.2f needed (2 mu)",
                                     best_r * per, threshold * per);
            }
            else
              why[side] = "the slopes end at " + amount(reach * unit);
            break;
          }
        }
      }
      (side == 0 ? a.reach_minus : a.reach_plus) = reach;
    }
    a.correctable = a.reach_minus > 0 || a.reach_plus > 0;
    const std::string w = why[0] == why[1] ? why[0] : why[0].empty() ? "+: " + why[1] : why[1].empty() ? "-: " + why[0] : "-: " + why[0] + "; +: " + why[1];
    a.reason = w;
    // Across the pads: a face narrower than the part's face there sees none of its edges.
    if (!a.correctable && i == 1) {
      const Aabb fl = bounding_box(m.fingers.left), fr = bounding_box(m.fingers.right);
      const double face = std::min(fl.size().y(), fr.size().y());
      a.reason += fmt("; the finger faces span y %.1f ... %.1f mm", -face / 2 * kMToMm, face / 2 * kMToMm) +
                  fmt("; a base wider than the part's face there plus %.1f mm each side would reach its edges",
                      s.quality.evaluation.position_m * kMToMm);
    }
  }
  return out;
}

std::vector<std::string> capture_lines(const CaptureAnalysis& c) {
  std::vector<std::string> lines;
  for (const AxisCapture& a : c.axes) {
    const double unit = a.angular ? kRadToDeg : kMToMm;
    std::string l = a.axis + ": ";
    if (a.correctable)
      l += fmt(a.angular ? "pushed back from %.1f to +%.1f deg (looked at +-%.1f)" : "pushed back from %.2f to +%.2f mm (looked at +-%.1f)",
               -a.reach_minus * unit + 0.0, a.reach_plus * unit, a.scanned * unit);  // + 0.0: no "-0.00"
    else
      l += "not corrected";
    if (!a.reason.empty()) l += (a.correctable ? "; " : ": ") + a.reason;
    lines.push_back(l);
  }
  return lines;
}

}  // namespace ff
