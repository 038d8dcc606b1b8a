// The finger-generator plugin interface (C++17): a parametrization turns a parameter vector
// and the scenario into a finger pair. A generator declares its parameters (name, unit,
// bounds, default, whether the optimizer may vary it); core resolves the values the user or
// the optimizer gives against them and calls generate().
//
// A parameter vector that gives no valid finger (outside bounds, a wall thinner than the
// printable minimum, an imprint that cuts through the finger, a script that fails) is refused
// by throwing InvalidDesign: the optimizer scores it Q = 0 and keeps the reason. Any other
// exception is a bug or an environment problem and stops the run.
//
// Finger frames (docs/frames.md): each finger solid lives in its own frame F, the inner
// (contact) face in the plane x_F = 0 with the body at x_F < 0, the tip at z_F = 0, the finger
// extending to z_F = −length, centred on y_F = 0. The left finger's frame is the TCP frame
// shifted along −x_T; the right finger's is rotated by π about z_T and shifted along +x_T, so
// both fingers close along their own +x_F.
//
// Part of the plugin SDK. FF_SDK_FINGERS_VERSION is the version of this interface and of every
// SDK type it carries (the Scenario, TriMesh, FingerHost, …); the loader refuses a fingers
// plugin built against another one, and tests/unit/sdk_digest_test.cpp fails when these headers
// change without it (docs/plugins.md, "Versions").
#pragma once
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "fingerforge/sdk/error.hpp"
#include "fingerforge/sdk/host.hpp"
#include "fingerforge/sdk/mesh.hpp"
#include "fingerforge/sdk/plugin.hpp"
#include "fingerforge/sdk/scenario.hpp"

// 1: the first versioned fingers interface (2026-12-18).
// 2: EngineSpec::name is empty unless the scenario names an engine (core fills in its default).
// 3: the plugins' scenario sections (Scenario::fingers.sections, sdk/section.hpp) replace PfoSpec and
//    IfmSpec, which core no longer reads.
// 4: QualitySpec::objective (the paper's Q or the aligned share first), OptimizerSpec::initial_step.
// 5: OptimizerSpec::algorithm defaults to crs2+nelder-mead.
#define FF_SDK_FINGERS_VERSION 5u

namespace ff {

/// A design the generator cannot make. what() says which parameter or which check and why.
/// An InputError, so that the CLI reports it as bad input (exit 2).
class InvalidDesign : public InputError {
 public:
  using InputError::InputError;
};

/// Parameter values keyed by name, in each parameter's own unit (mm, deg, or none).
using ParamValues = std::map<std::string, double>;

/// "depth [mm], funnel [deg], …", or "(none)": for messages that list what is known.
inline std::string parameter_names(const std::vector<ParamSpec>& specs) {
  std::string out;
  for (const auto& p : specs) out += (out.empty() ? "" : ", ") + p.name + (p.unit.empty() ? "" : " [" + p.unit + "]");
  return out.empty() ? "(none)" : out;
}

/// Design parameters in a section: `name_mm: {start, min, max, fixed}` (the key's suffix _mm or
/// _deg is the unit, none for a dimensionless one; min and max default to start, fixed to false).
inline std::vector<ParamSpec> read_parameters(SectionFields f) {
  std::vector<ParamSpec> out;
  for (const std::string& k : f.keys()) {
    ParamSpec p;
    const auto us = k.rfind('_');
    const std::string suffix = us == std::string::npos ? "" : k.substr(us + 1);
    if (suffix == "mm" || suffix == "deg") {
      p.name = k.substr(0, us);
      p.unit = suffix;
    } else {
      p.name = k;
    }
    SectionFields pf = f.map(k);
    p.start = pf.number("start");
    p.fixed = pf.boolean("fixed", false);
    p.min = pf.number("min", p.start);
    p.max = pf.number("max", p.start);
    pf.finish();
    if (p.min > p.max) pf.fail_key("min", "min is greater than max");
    if (p.start < p.min || p.start > p.max) pf.fail_key("start", "start lies outside [min, max]");
    out.push_back(p);
  }
  f.finish();
  return out;
}

/// The section of the scenario (fingers.<name>) written under any of `names` (a plugin's name
/// and aliases), or nullptr. Two of them at once is an InputError.
inline const SectionNode* find_section(const Scenario& s, const std::vector<std::string>& names, std::string* written_as = nullptr) {
  const SectionNode* found = nullptr;
  for (const std::string& n : names) {
    const auto it = s.fingers.sections.find(n);
    if (it == s.fingers.sections.end()) continue;
    if (found) throw InputError(s.file.string() + ": fingers." + n + ": the same plugin's section is written twice (also as fingers." + *written_as + ")");
    found = &it->second;
    if (written_as) *written_as = n;
  }
  return found;
}

/// Applies scenario overrides (`fingers.<method>.parameters`) to a generator's defaults by
/// name; an override naming no declared parameter, or in another unit, is an InputError that
/// starts with `where` (the file and the section) and lists the known ones.
inline std::vector<ParamSpec> apply_overrides(std::vector<ParamSpec> defaults, const std::vector<ParamSpec>& overrides,
                                              const std::string& where) {
  for (const ParamSpec& o : overrides) {
    bool found = false;
    for (ParamSpec& d : defaults) {
      if (d.name != o.name) continue;
      if (d.unit != o.unit)
        throw InputError(where + "." + o.name + (o.unit.empty() ? "" : "_" + o.unit) + ": parameter '" + o.name +
                         "' is in " + (d.unit.empty() ? "no unit (write the key without a suffix)" : d.unit) +
                         (d.unit.empty() ? "" : " (write the key as " + d.name + "_" + d.unit + ")"));
      d.start = o.start;
      d.min = o.min;
      d.max = o.max;
      d.fixed = o.fixed;
      found = true;
    }
    if (!found) throw InputError(where + ": unknown parameter '" + o.name + "'; known: " + parameter_names(defaults));
  }
  return defaults;
}

enum class Side { Left, Right };
inline const char* to_string(Side s) { return s == Side::Left ? "left" : "right"; }

struct FingerPair {
  TriMesh left, right;       ///< metres, in their finger frames
  std::string description;   ///< e.g. "base shapes" or "pfo-openscad diameter=10 ..."
  std::string method;        ///< generator that made them ("base" for the scenario's base shapes)
  std::map<std::string, double> params;  ///< the values they were made with (parameter units)
  /// The mounting face of each finger: the plane z_F = mount_z (its back end), normal −z_F,
  /// where it is bolted to the gripper's jaw. The TCP lies tcp_depth in front of the tips.
  double mount_z_left_m = 0, mount_z_right_m = 0;
  double tcp_depth_m = 0;
  /// The pose the pair was made to hold the object in, for a method that defines one (IFM:
  /// the imprint pose): each finger closed by closed_travel_m from open, the object moved from
  /// its nominal grasp pose by closed_shift_x_T_m along x_T (centred between the coupled
  /// fingers). NaN travel: the method defines no such pose (PFO fingers touch where they touch).
  double closed_travel_m = std::numeric_limits<double>::quiet_NaN();
  double closed_shift_x_T_m = 0;
  const TriMesh& mesh(Side s) const { return s == Side::Left ? left : right; }
};

/// Pose of a finger frame in the TCP frame with the gripper fully open.
inline Pose X_TF_open(const Scenario& s, Side side) {
  const double gap_open = s.gripper.closed_gap_m + s.gripper.stroke_m;
  Pose X = Pose::Identity();
  if (side == Side::Right) X.linear() = Eigen::AngleAxisd(3.14159265358979323846, Vec3::UnitZ()).toRotationMatrix();
  X.translation() = Vec3(side == Side::Left ? -gap_open / 2 : gap_open / 2, 0, s.fingers.tcp_depth_m);
  return X;
}

/// Pose of a finger frame in the TCP frame with the finger closed by travel_m from open.
inline Pose X_TF_closed(const Scenario& s, Side side, double travel_m) {
  Pose X_FFc = Pose::Identity();  // fingers close along their own +x_F
  X_FFc.translation() = Vec3(travel_m, 0, 0);
  return X_TF_open(s, side) * X_FFc;
}

/// What a generator gets: the scenario, its object mesh (m, object frame, closed), values for
/// every declared parameter (already checked against the bounds by core) and core's services.
struct FingerRequest {
  const Scenario* scenario = nullptr;
  const TriMesh* object = nullptr;
  ParamValues values;
  const FingerHost* host = nullptr;  ///< never null in a request from core
};

class FingerGenerator {
 public:
  virtual ~FingerGenerator() = default;
  /// The parameters this method offers for this scenario, with defaults and bounds. Scenario
  /// entries under fingers.<method>.parameters override defaults and bounds by name.
  virtual std::vector<ParamSpec> parameters(const Scenario& s) const = 0;
  /// Makes the pair. Throws InvalidDesign for a design that cannot be made.
  virtual FingerPair generate(const FingerRequest& request) const = 0;
};

template <>
struct InterfaceVersion<FF_PLUGIN_FINGERS> {
  static constexpr std::uint32_t value = FF_SDK_FINGERS_VERSION;
};

}  // namespace ff
