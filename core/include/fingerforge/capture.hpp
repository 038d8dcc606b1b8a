// Which axes a finger pair can correct, and how far: a geometric analysis of the fingers at the
// nominal grasp, before any simulation (docs/quality.md, "What the fingers correct").
//
// Closing fingers move a part that arrives off its pose only through slopes under their faces.
// For an offset d of the grasp along one TCP axis, the analysis closes each finger alone onto
// the part at that offset (the distance fields of core's contacts say when it first touches)
// and sums the two travels: the closure C(d). Coupled fingers with a part free to slide along
// the closing axis end with both touching, at C/2 each. Moving the part back towards its pose
// changes C; the grip F does work F·dC along that motion, friction at the two pads costs
// 2μF per unit of sliding (translation) or 2μF·r (rotation, r the pads' lever about the axis).
// So the part is pushed back iff −sign(d)·dC/dd > 2μ (or 2μr), i.e. the slope beats friction
// (a symmetric V-groove: tan θ > μ). The capture reach is the largest |d| up to which every
// offset is pushed back. Along the closing axis the pinch itself centres the part, as far as
// the open fingers clear it. Approximations: the pads' friction lever for turns (half their
// separation for thy and thz, two thirds of the narrower face's half-width for thx); the part's
// weight and its fixture are left out (a way back into the fixture is taken after the lift).
#pragma once
#include <array>
#include <string>
#include <vector>

#include "fingerforge/grasp.hpp"
#include "fingerforge/units.hpp"

namespace ff {

struct AxisCapture {
  std::string axis;          ///< x y z thx thy thz (TCP frame)
  bool angular = false;
  bool correctable = false;  ///< pushed back over some reach on at least one side
  double reach_minus = 0;    ///< how far an offset towards −axis is pushed back (m or rad)
  double reach_plus = 0;     ///< likewise towards +axis
  double scanned = 0;        ///< the largest offset looked at (m or rad): the uncertainty, or the sweep
  std::string reason;        ///< why not (or what limits the reach), in words and numbers
};

struct CaptureAnalysis {
  std::array<AxisCapture, 6> axes;
};

struct CaptureSettings {
  double step_m = 0.00025;    ///< scan step of the translations
  double step_rad = 0.5 * units::kDegToRad;  ///< and of the rotations
  double touch_m = 2e-5;      ///< penetration that counts as touching
};

/// The analysis of the model's fingers at its scenario's nominal grasp. Scans each axis out to
/// the scenario's evaluation uncertainty (or its sweep on that axis, if larger).
CaptureAnalysis analyze_capture(const GraspModel& model, const CaptureSettings& settings = {});

/// "y: pushed back from −2.0 … +2.5 mm" or "thx: not correctable: …", one line per axis.
std::vector<std::string> capture_lines(const CaptureAnalysis& a);

}  // namespace ff
