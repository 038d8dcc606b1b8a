// The scenario as plugins see it: everything fingerforge knows about one object and one task,
// parsed from YAML by core (lengths mm, angles deg, masses g, forces N in the file; see
// docs/scenario.md) and converted to SI once. Every field below is SI unless its name says
// otherwise. Finger generators get it whole (FingerGenerator::parameters, FingerRequest), so its
// layout is part of the fingers interface (sdk/fingers.hpp, FF_SDK_FINGERS_VERSION).
// Part of the plugin SDK (header-only).
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fingerforge/sdk/pose.hpp"
#include "fingerforge/sdk/section.hpp"

namespace ff {

/// TCP-frame axes: translation along x, y, z, rotation about x, y, z (docs/frames.md).
inline constexpr std::array<const char*, 6> kTcpAxes = {"x", "y", "z", "thx", "thy", "thz"};
/// Index of an axis name in kTcpAxes, or -1.
inline int tcp_axis_index(const std::string& name) {
  for (std::size_t i = 0; i < kTcpAxes.size(); ++i)
    if (name == kTcpAxes[i]) return static_cast<int>(i);
  return -1;
}

/// The TCP-frame axes an alignment test ignores.
struct FreeAxes {
  std::array<bool, 6> axis{};  ///< by kTcpAxes index
  bool any() const { return std::find(axis.begin(), axis.end(), true) != axis.end(); }
  /// "y thy", or "none".
  std::string text() const {
    std::string t;
    for (std::size_t i = 0; i < axis.size(); ++i)
      if (axis[i]) {
        if (!t.empty()) t += ' ';
        t += kTcpAxes[i];
      }
    return t.empty() ? "none" : t;
  }
};

/// The scenario's alignment test (paper Eq. 2; alignment_criterion.hpp).
struct AlignmentSpec {
  double w_lin = 1.0;    ///< per mm
  double w_ang = 0.25;   ///< per degree
  double epsilon = 1.0;
  FreeAxes free;         ///< TCP-frame axes the test ignores (`alignment.free`; default none)
  /// "paper": w_lin, w_ang as given, < ε; "code": the public code's 1/mm and 1/°, ≤ ε.
  std::string weights = "paper";
  /// "grasp_point" (the object's point at the nominal TCP) or "origin" (the mesh's origin).
  std::string reference = "grasp_point";
  Vec3 p_OR = Vec3::Zero();  ///< the reference point in the object frame, m (set by the scenario parser)
};

struct GripperPreset;

/// One design parameter of a finger method. `unit` is "mm", "deg" or "" (dimensionless);
/// values are kept in that unit, because that is what OpenSCAD scripts and users speak.
struct ParamSpec {
  std::string name;
  std::string unit;
  double start = 0, min = 0, max = 0;
  bool fixed = false;  ///< held at `start`; the optimizer does not vary it
};

struct FingerShape {
  enum class Kind { Block, Round };
  Kind kind = Kind::Block;
  double thickness_m = 0.01;  ///< along the closing axis (x of the finger frame); = diameter for round
  double width_m = 0.01;      ///< across (y); = diameter for round
  double length_m = 0.05;     ///< along the finger (z)
};
inline const char* to_string(FingerShape::Kind k) { return k == FingerShape::Kind::Block ? "block" : "round"; }

struct ObjectSpec {
  std::filesystem::path mesh;  ///< .stl, .obj or .scad (rendered through openscad)
  double mass_kg = 0.05;
  Pose X_WO = Pose::Identity();  ///< object on its fixture, before settling
};

struct FixtureSpec {
  std::optional<std::filesystem::path> mesh;  ///< none: the object rests on the ground plane
  Pose X_WF = Pose::Identity();
};

/// The distance field of one solid (core's solid_field.hpp builds it from these).
struct FieldSettings {
  double voxel_m = 0.0002;           ///< fine field resolution
  double sample_spacing_m = 0.001;   ///< largest distance between neighbouring surface samples
  double interior_band_m = 0.002;    ///< depth below the surface that the fine field resolves
};

/// Contact geometry (solid_field.hpp): the same for every solid of the scenario.
struct ContactSpec {
  FieldSettings field;      ///< voxel, sample spacing, interior band of every solid's field
  int points_per_pair = 8;  ///< manifold points per touching pair (constraint engines)
};

struct MaterialSpec {
  double mu_finger_object = 0.4;
  double mu_object_fixture = 0.4;
  double mu_other = 0.4;  ///< gripper–fixture and anything else
  double restitution = 0.0;
};

struct GripperSpec {
  std::filesystem::path urdf;
  std::string base_link, left_joint, right_joint;  ///< from the URDF
  double stroke_m = 0.02;     ///< total: the change of the gap between the fingers, open → closed
  double force_N = 50;        ///< grip force (each finger pushes with this)
  double finger_mass_kg = 0.05;
  double closed_gap_m = 0.0;  ///< gap between the finger frames when fully closed
  double base_size_m[3] = {0.08, 0.04, 0.02};  ///< gripper body box below the finger mounts
  /// The real gripper this is (scenarios/grippers/, gripper_preset.hpp), when the scenario names
  /// one under gripper.preset: the printed fingers then carry its mounting interface.
  std::shared_ptr<const GripperPreset> preset;
};

struct FingersSpec {
  FingerShape left, right;
  double tcp_depth_m = 0.01;  ///< distance from the fingertips back to the TCP along the approach axis
  std::string method = "pfo";  ///< "pfo", "ifm" or the name of a fingers plugin
  double min_wall_m = 0.001;   ///< thinnest printable wall; thinner designs are refused
  double wall_check_cell_m = 0.0005;  ///< column spacing of the printability check's wall measurement
  /// fingers.<name>: every other key under `fingers`, a section of the fingers plugin so named
  /// (or so aliased), as written; core does not read them, the plugin does (sdk/section.hpp).
  std::map<std::string, SectionNode> sections;
};

struct ProtocolSpec {
  double time_step_s = 0.001;
  double settle_s = 0.3;
  double approach_distance_m = 0.02;
  double approach_speed_m_s = 0.1;
  double close_speed_m_s = 0.1;
  double rest_speed_m_s = 0.002;
  double rest_timeout_s = 1.0;
  double lift_distance_m = 0.05;
  double lift_speed_m_s = 0.1;
  double hold_s = 0.5;
  double max_penetration_m = 0.005;
  double max_speed_m_s = 5.0;
  double drop_distance_m = 0.01;  ///< the grasped point slipping more than this in the TCP frame: dropped
};


struct PerturbationSpec {
  int grasps = 100;
  double position_m = 0.003;
  double angle_rad = 8.0 * 3.14159265358979323846 / 180.0;
  std::string distribution = "uniform";  ///< or "gaussian"
};

struct QualitySpec {
  std::map<std::string, double> weights{{"S", 1}, {"C", 0}, {"R", 0}, {"A", 1}, {"W", 0.1}, {"T", 0.01}, {"V", 0.01}};
  /// What the optimizer maximizes: "paper" (Q), or "aligned" (the aligned fraction of the
  /// evaluation set, Q breaking ties; quality.hpp: design_score).
  std::string objective = "paper";
  PerturbationSpec evaluation;
  PerturbationSpec robustness{0, 0.010, 15.0 * 3.14159265358979323846 / 180.0, "uniform"};
  double stress_limit_Pa = 25e6;
  double volume_limit_m3 = 200e-6;
  double coverage_radius_m = 0.001;
  double coverage_angle_rad = 15.0 * 3.14159265358979323846 / 180.0;
};

/// One offset sweep: the nominal grasp offset along one axis of the TCP frame.
struct SweepAxis {
  std::string axis;  ///< x, y, z (translation, m) or thx, thy, thz (rotation, rad)
  double min = 0, step = 0, max = 0;
  int samples() const { return static_cast<int>(std::floor((max - min) / step + 1e-9)) + 1; }
  double value(int i) const { return min + step * i; }
  bool angular() const { return axis.size() == 3; }
};

struct EngineSpec {
  std::string name;  ///< the scenario's engine.name, or core's default engine
  std::map<std::string, std::string> settings;
};

struct OptimizerSpec {
  std::string name = "nlopt";
  /// a global search for half the budget, then Nelder–Mead from its best (tests/bench/strategies.sh)
  std::string algorithm = "crs2+nelder-mead";
  int budget = 60;
  double wall_time_s = 0;  ///< 0: unlimited
  double tolerance = 1e-3;
  double initial_step = 0.1;  ///< first simplex / trust-region size in the unit box
};

struct Scenario {
  std::filesystem::path file;  ///< the YAML file
  std::string name;
  std::string description;
  ObjectSpec object;
  FixtureSpec fixture;
  MaterialSpec material;
  ContactSpec contact;
  GripperSpec gripper;
  FingersSpec fingers;
  Pose X_OT_nominal = Pose::Identity();  ///< the nominal grasp: TCP pose in the object frame
  ProtocolSpec protocol;
  AlignmentSpec alignment;
  QualitySpec quality;
  std::vector<SweepAxis> sweeps;
  EngineSpec engine;
  OptimizerSpec optimizer;
  std::uint64_t seed = 1;

  int sweep_grasp_count() const {
    int n = 0;
    for (const auto& a : sweeps) n += a.samples();
    return n;
  }
};

}  // namespace ff
