#include "fingerforge/scenario.hpp"

#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <algorithm>
#include <iterator>
#include <sstream>

#include "fingerforge/sdk/error.hpp"
#include "fingerforge/mesh_io.hpp"
#include "fingerforge/units.hpp"
#include "fingerforge/gripper_preset.hpp"
#include "scenario_fields.hpp"
#include "yaml_fields.hpp"

namespace ff {

using yaml::Fields;
using namespace units;

FingerShape read_shape(Fields f) {
  FingerShape s;
  const std::string kind = f.choice("shape", {"block", "round"});
  if (kind == "block") {
    s.kind = FingerShape::Kind::Block;
    const auto size = f.numbers("size_mm", 3);
    for (int i = 0; i < 3; ++i)
      if (size[i] <= 0) f.fail_key("size_mm", "sizes must be > 0 mm (thickness along closing, width, length)");
    s.thickness_m = size[0] * kMmToM;
    s.width_m = size[1] * kMmToM;
    s.length_m = size[2] * kMmToM;
  } else {
    s.kind = FingerShape::Kind::Round;
    const double d = f.number_in("diameter_mm", 0, 1000, std::nullopt, true) * kMmToM;
    s.thickness_m = s.width_m = d;
    s.length_m = f.number_in("length_mm", 0, 10000, std::nullopt, true) * kMmToM;
  }
  f.finish();
  return s;
}

namespace {

std::filesystem::path relative_file(Fields& f, const std::string& key, const std::filesystem::path& dir,
                                    const std::vector<std::string>& extensions) {
  const std::string s = f.string(key);
  const std::filesystem::path p = std::filesystem::path(s).is_absolute() ? std::filesystem::path(s) : dir / s;
  std::string ext = p.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (std::find(extensions.begin(), extensions.end(), ext) == extensions.end()) {
    std::string list;
    for (const auto& e : extensions) list += (list.empty() ? "" : ", ") + e;
    f.fail_key(key, "'" + s + "' has extension '" + ext + "'; one of " + list + " was expected");
  }
  // a name the system refuses to look up is this field's error too, not an escaping filesystem_error
  if (const std::string why = regular_file_problem(p); !why.empty()) f.fail_key(key, "file '" + p.string() + "' " + why);
  return p;
}

// A pose in a file: {xyz_mm: [x, y, z], rpy_deg: [roll, pitch, yaw]}, both optional.
Pose read_pose(Fields f) {
  const std::vector<double> xyz = f.has("xyz_mm") ? f.numbers("xyz_mm", 3) : std::vector<double>{0, 0, 0};
  const std::vector<double> rpy = f.has("rpy_deg") ? f.numbers("rpy_deg", 3) : std::vector<double>{0, 0, 0};
  f.finish({"xyz_mm", "rpy_deg"});
  return make_pose(Vec3(xyz[0], xyz[1], xyz[2]) * kMmToM, Vec3(rpy[0], rpy[1], rpy[2]) * kDegToRad);
}

// Parameters: {name_unit: {start, min, max, fixed}} where the key's suffix is the unit.
PerturbationSpec read_perturbation(Fields f, PerturbationSpec d) {
  d.grasps = f.integer_in("grasps", 0, 1000000, d.grasps);
  d.position_m = f.number_in("position_mm", 0, 1000, d.position_m * kMToMm) * kMmToM;
  d.angle_rad = f.number_in("angle_deg", 0, 180, d.angle_rad * kRadToDeg) * kDegToRad;
  d.distribution = f.choice("distribution", {"uniform", "gaussian"}, d.distribution);
  f.finish();
  return d;
}

// Offset of the first byte that is not part of valid UTF-8 (or a NUL), or npos. urdfdom parses
// with TinyXML 2.6, which reads past the end of its buffer on some invalid UTF-8 lead bytes
// (found by tests/fuzz/run, fuzz_urdf): such files are refused before they reach it.
// `alignment.free`: a list of TCP-frame axis names, each at most once.
FreeAxes parse_free_axes(Fields& f, const std::string& key) {
  const YAML::Node list = f.node(key);
  const std::string allowed = "x y z thx thy thz";
  if (!list.IsSequence()) f.fail(list, f.field(key), "a list of TCP-frame axes expected, e.g. [y, thy] (of " + allowed + ")");
  FreeAxes free;
  for (const YAML::Node& item : list) {
    const int i = item.IsScalar() ? tcp_axis_index(item.Scalar()) : -1;
    if (i < 0)
      f.fail(item, f.field(key), "'" + (item.IsScalar() ? item.Scalar() : std::string("(not a name)")) +
                                     "' is not a TCP-frame axis; one of " + allowed + " expected (docs/frames.md)");
    if (free.axis[i]) f.fail(item, f.field(key), "'" + item.Scalar() + "' is listed twice");
    free.axis[i] = true;
  }
  return free;
}

std::size_t invalid_utf8_at(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    int n = c < 0x80 ? 0 : (c >> 5) == 0x6 ? 1 : (c >> 4) == 0xE ? 2 : (c >> 3) == 0x1E ? 3 : -1;
    if (c == 0 || n < 0 || (n == 1 && c < 0xC2) || (n == 3 && c > 0xF4)) return i;
    if (i + n >= s.size() + (n == 0 ? 1 : 0) && n > 0) return i;
    for (int k = 1; k <= n; ++k)
      if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return i;
    i += static_cast<std::size_t>(n) + 1;
  }
  return std::string::npos;
}

void read_urdf(Fields& gf, GripperSpec& g) {
  const std::string text = read_file(g.urdf);
  if (const std::size_t bad = invalid_utf8_at(text); bad != std::string::npos)
    gf.fail_key("urdf", g.urdf.string() + " is not valid URDF: byte " + std::to_string(bad) +
                            " is not valid UTF-8 text (expected an XML file)");
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(text);
  } catch (const std::exception& e) {
    gf.fail_key("urdf", g.urdf.string() + " is not valid URDF (" + e.what() + ")");
  }
  if (!model) gf.fail_key("urdf", g.urdf.string() + " is not valid URDF (urdfdom could not parse it)");
  if (!model->getRoot()) gf.fail_key("urdf", g.urdf.string() + " has no root link");
  g.base_link = model->getRoot()->name;
  std::vector<urdf::JointConstSharedPtr> prismatic;
  for (const auto& [name, j] : model->joints_)
    if (j->type == urdf::Joint::PRISMATIC) prismatic.push_back(j);
  if (prismatic.size() != 2)
    gf.fail_key("urdf", g.urdf.string() + " has " + std::to_string(prismatic.size()) +
                            " prismatic joints; a parallel gripper with exactly two (one per finger) was expected");
  // Left is the finger on the −x side of the base (see docs/frames.md).
  auto origin_x = [](const urdf::JointConstSharedPtr& j) { return j->parent_to_joint_origin_transform.position.x; };
  if (origin_x(prismatic[0]) > origin_x(prismatic[1])) std::swap(prismatic[0], prismatic[1]);
  g.left_joint = prismatic[0]->name;
  g.right_joint = prismatic[1]->name;
  double travel = 0, effort = 0;
  for (const auto& j : prismatic) {
    if (!j->limits) gf.fail_key("urdf", g.urdf.string() + ": joint '" + j->name + "' has no <limit>; lower/upper/effort expected");
    const double t = j->limits->upper - j->limits->lower;
    if (!(t > 0)) gf.fail_key("urdf", g.urdf.string() + ": joint '" + j->name + "' has upper <= lower; a positive travel was expected");
    if (!(j->limits->effort > 0)) gf.fail_key("urdf", g.urdf.string() + ": joint '" + j->name + "' has effort <= 0; the grip force in N was expected");
    travel += t;
    effort = j->limits->effort;
  }
  g.stroke_m = travel;
  g.force_N = effort;
  if (const auto link = model->getLink(prismatic[0]->child_link_name); link && link->inertial)
    g.finger_mass_kg = link->inertial->mass;
}

// object: the part to grasp: its mesh, mass and pose on the fixture
void read_object(Fields& f, Scenario& s, const std::filesystem::path& dir) {
  s.object.mesh = relative_file(f, "mesh", dir, {".stl", ".obj", ".scad"});
  s.object.mass_kg = f.number_in("mass_g", 0, 1e6, std::nullopt, true) * kGToKg;
  if (f.has("pose")) s.object.X_WO = read_pose(f.map("pose"));
  f.finish({"pose"});
}

// fixture: what the part sits on (none: the ground plane)
void read_fixture(Fields& f, Scenario& s, const std::filesystem::path& dir) {
  s.fixture.mesh = relative_file(f, "mesh", dir, {".stl", ".obj", ".scad"});
  if (f.has("pose")) s.fixture.X_WF = read_pose(f.map("pose"));
  f.finish({"pose"});
}

// material: friction and restitution of the pairs that touch
void read_material(Fields& f, Scenario& s, const std::filesystem::path&) {
  s.material.mu_finger_object = f.number_in("friction_finger_object", 0, 10, 0.4);
  s.material.mu_object_fixture = f.number_in("friction_object_fixture", 0, 10, s.material.mu_finger_object);
  s.material.mu_other = f.number_in("friction_other", 0, 10, s.material.mu_object_fixture);
  s.material.restitution = f.number_in("restitution", 0, 1, 0.0);
  f.finish();
}

// gripper: the gripper model (URDF), its stroke and force, and optionally the real gripper it is
void read_gripper(Fields& f, Scenario& s, const std::filesystem::path& dir) {
  s.gripper.urdf = relative_file(f, "urdf", dir, {".urdf"});
  read_urdf(f, s.gripper);
  if (f.has("stroke_mm")) s.gripper.stroke_m = f.number_in("stroke_mm", 0, 1000, std::nullopt, true) * kMmToM;
  else f.node("stroke_mm", false);
  if (f.has("force_n")) s.gripper.force_N = f.number_in("force_n", 0, 100000, std::nullopt, true);
  else f.node("force_n", false);
  if (f.has("finger_mass_g")) s.gripper.finger_mass_kg = f.number_in("finger_mass_g", 0, 1e5, std::nullopt, true) * kGToKg;
  else f.node("finger_mass_g", false);
  s.gripper.closed_gap_m = f.number_in("closed_gap_mm", 0, 1000, 0.0) * kMmToM;
  if (f.has("preset")) {
    // The real gripper the fingers are made for: its mounting interface goes onto the printed
    // fingers, and the stroke and force asked for here must be ones it has.
    const std::filesystem::path file = relative_file(f, "preset", dir, {".yaml"});
    s.gripper.preset = std::make_shared<const GripperPreset>(load_gripper_preset(file));
    const GripperPreset& p = *s.gripper.preset;
    auto num = [](double v) {
      std::ostringstream o;
      o << v;
      return o.str();
    };
    if (s.gripper.stroke_m > p.stroke_m * (1 + 1e-9))
      f.fail_key("stroke_mm", num(s.gripper.stroke_m * kMToMm) + " mm is more than the stroke of " + p.name + " (" +
                                  num(p.stroke_m * kMToMm) + " mm)");
    if (s.gripper.force_N < p.force_min_N * (1 - 1e-9) || s.gripper.force_N > p.force_max_N * (1 + 1e-9))
      f.fail_key("force_n", num(s.gripper.force_N) + " N is outside the grip force range of " + p.name + " (" +
                                num(p.force_min_N) + "–" + num(p.force_max_N) + " N)");
  }
  f.finish();
}

// A YAML node as the SDK's SectionNode (what plugins read their sections from).
SectionNode section_node(const YAML::Node& n, const std::filesystem::path& file) {
  SectionNode out;
  const YAML::Mark m = n.Mark();
  out.line = m.line >= 0 ? m.line + 1 : 0;
  out.column = m.line >= 0 ? m.column + 1 : 0;
  if (n.IsScalar()) {
    out.kind = SectionNode::Kind::Scalar;
    out.scalar = n.Scalar();
  } else if (n.IsSequence()) {
    out.kind = SectionNode::Kind::Sequence;
    for (const auto& item : n) out.items.push_back(section_node(item, file));
  } else if (n.IsMap()) {
    out.kind = SectionNode::Kind::Map;
    for (const auto& kv : n) {
      if (!kv.first.IsScalar())
        throw InputError(yaml::location(file, kv.first.Mark()) + ": a key must be a plain name, not a list or a map");
      out.keys.push_back(kv.first.Scalar());
      out.items.push_back(section_node(kv.second, file));
    }
  }
  return out;
}

// fingers: the base shapes, the TCP depth, the method; the plugins' sections kept for them
void read_fingers(Fields& f, Scenario& s, const std::filesystem::path&) {
  Fields base = f.map("base");
  s.fingers.left = read_shape(base.map("left"));
  s.fingers.right = read_shape(base.map("right"));
  base.finish();
  s.fingers.tcp_depth_m = f.number_in("tcp_depth_mm", 0, 1000, 10.0) * kMmToM;
  s.fingers.method = f.string("method", "pfo");
  s.fingers.min_wall_m = f.number_in("min_wall_mm", 0.1, 100, 1.0) * kMmToM;
  s.fingers.wall_check_cell_m = f.number_in("wall_check_cell_mm", 0.05, 5, 0.5) * kMmToM;
  // Every other key is a fingers plugin's own section, read by that plugin (finger_design.cpp,
  // check_finger_sections): kept as written, with where it was written.
  for (const std::string& key : f.keys())
    if (std::find(std::begin(kCoreFingersKeys), std::end(kCoreFingersKeys), key) == std::end(kCoreFingersKeys)) s.fingers.sections[key] = section_node(f.node(key, false), f.file());
  f.finish();
}

// grasp: the nominal grasp: the TCP pose in the object frame
void read_grasp(Fields& f, Scenario& s, const std::filesystem::path&) {
  s.X_OT_nominal = read_pose(f.map("nominal"));
  f.finish();
}

// protocol: the timing and limits of the simulated grasp
void read_protocol(Fields& f, Scenario& s, const std::filesystem::path&) {
  ProtocolSpec& p = s.protocol;
  p.time_step_s = f.number_in("time_step_ms", 0.01, 20, 1.0) * 1e-3;
  p.settle_s = f.number_in("settle_s", 0, 10, p.settle_s);
  p.approach_distance_m = f.number_in("approach_mm", 0, 1000, 20) * kMmToM;
  p.approach_speed_m_s = f.number_in("approach_speed_mm_s", 0, 10000, 100, true) * kMmToM;
  p.close_speed_m_s = f.number_in("close_speed_mm_s", 0, 10000, 100, true) * kMmToM;
  p.rest_speed_m_s = f.number_in("rest_speed_mm_s", 0, 1000, 2, true) * kMmToM;
  p.rest_timeout_s = f.number_in("rest_timeout_s", 0, 100, p.rest_timeout_s, true);
  p.lift_distance_m = f.number_in("lift_mm", 0, 1000, 50, true) * kMmToM;
  p.lift_speed_m_s = f.number_in("lift_speed_mm_s", 0, 10000, 100, true) * kMmToM;
  p.hold_s = f.number_in("hold_s", 0, 100, p.hold_s);
  p.max_penetration_m = f.number_in("max_penetration_mm", 0, 100, 5, true) * kMmToM;
  p.max_speed_m_s = f.number_in("max_speed_m_s", 0, 1000, p.max_speed_m_s, true);
  p.drop_distance_m = f.number_in("drop_distance_mm", 0, 1000, 10, true) * kMmToM;
  f.finish();
}

// contact: the contact geometry of every solid (distance fields, samples)
void read_contact(Fields& f, Scenario& s, const std::filesystem::path&) {
  FieldSettings& c = s.contact.field;
  c.voxel_m = f.number_in("voxel_mm", 0.02, 2, c.voxel_m * kMToMm, true) * kMmToM;
  c.sample_spacing_m = f.number_in("sample_spacing_mm", 0.1, 10, c.sample_spacing_m * kMToMm, true) * kMmToM;
  c.interior_band_m = f.number_in("interior_band_mm", 0.1, 50, c.interior_band_m * kMToMm, true) * kMmToM;
  s.contact.points_per_pair = f.integer_in("points_per_pair", 1, 64, s.contact.points_per_pair);
  f.finish();
}

// alignment: the alignment test of paper Eq. 2 and its readings
void read_alignment(Fields& f, Scenario& s, const std::filesystem::path&) {
  s.alignment.w_lin = f.number_in("w_lin", 0, 1e6, 1.0);
  s.alignment.w_ang = f.number_in("w_ang", 0, 1e6, 0.25);
  s.alignment.epsilon = f.number_in("epsilon", 0, 1e6, 1.0, true);
  s.alignment.weights = f.choice("weights", {"paper", "code"}, "paper");
  if (s.alignment.weights == "code" && (f.has("w_lin") || f.has("w_ang")))
    f.fail(f.node("weights"), f.field("weights"), "'code' sets w_lin and w_ang itself (1/mm, 1/deg); remove w_lin and w_ang or the weights key");
  if (f.has("free")) s.alignment.free = parse_free_axes(f, "free");
  s.alignment.reference = f.choice("reference", {"grasp_point", "origin"}, "grasp_point");
  f.finish();
}

// quality: the weights of Q, the evaluation and robustness sets, the index limits
void read_quality(Fields& f, Scenario& s, const std::filesystem::path&) {
  if (f.has("weights")) {
    Fields w = f.map("weights");
    for (const char* k : {"S", "C", "R", "A", "W", "T", "V"}) s.quality.weights[k] = w.number_in(k, 0, 1000, s.quality.weights[k]);
    w.finish();
  } else {
    f.node("weights", false);
  }
  s.quality.objective = f.choice("objective", {"paper", "aligned"}, "paper");
  if (f.has("evaluation")) s.quality.evaluation = read_perturbation(f.map("evaluation"), s.quality.evaluation);
  else f.node("evaluation", false);
  if (f.has("robustness")) s.quality.robustness = read_perturbation(f.map("robustness"), s.quality.robustness);
  else f.node("robustness", false);
  s.quality.stress_limit_Pa = f.number_in("stress_limit_mpa", 0, 1e6, 25, true) * 1e6;
  s.quality.volume_limit_m3 = f.number_in("volume_limit_cm3", 0, 1e9, 200, true) * 1e-6;
  s.quality.coverage_radius_m = f.number_in("coverage_radius_mm", 0, 1000, 1, true) * kMmToM;
  s.quality.coverage_angle_rad = f.number_in("coverage_angle_deg", 0, 180, 15, true) * kDegToRad;
  f.finish();
}

// experiments: the offset sweeps of the alignment experiment
void read_experiments(Fields& f, Scenario& s, const std::filesystem::path&) {
  if (f.has("sweeps")) {
    Fields sw = f.map("sweeps");
    const std::vector<std::pair<std::string, std::string>> axes{
        {"x_mm", "x"}, {"y_mm", "y"}, {"z_mm", "z"}, {"thx_deg", "thx"}, {"thy_deg", "thy"}, {"thz_deg", "thz"}};
    for (const auto& [key, axis] : axes) {
      if (!sw.has(key)) {
        sw.node(key, false);
        continue;
      }
      Fields a = sw.map(key);
      SweepAxis ax;
      ax.axis = axis;
      const double to_si = ax.angular() ? kDegToRad : kMmToM;
      ax.min = a.number("min") * to_si;
      ax.step = a.number("step") * to_si;
      ax.max = a.number("max") * to_si;
      if (!(ax.step > 0)) a.fail_key("step", "step must be > 0");
      if (ax.min > ax.max) a.fail_key("min", "min is greater than max");
      a.finish();
      s.sweeps.push_back(ax);
    }
    sw.finish();
  } else {
    f.node("sweeps", false);
  }
  f.finish();
}

// engine: the physics engine and its settings
void read_engine(Fields& f, Scenario& s, const std::filesystem::path&) {
  s.engine.name = f.string("name", kDefaultEngine);
  if (f.has("settings")) {
    const YAML::Node set = f.node("settings");
    if (!set.IsMap()) f.fail_key("settings", "a map of setting: value was expected");
    for (const auto& kv : set) {
      if (!kv.second.IsScalar()) f.fail(kv.second, f.field("settings." + f.key_name(kv.first)), "a scalar value was expected");
      s.engine.settings[f.key_name(kv.first)] = kv.second.Scalar();
    }
  } else {
    f.node("settings", false);
  }
  f.finish();
}

// optimizer: the optimizer plugin, algorithm and budget
void read_optimizer(Fields& f, Scenario& s, const std::filesystem::path&) {
  s.optimizer.name = f.string("name", "nlopt");
  s.optimizer.algorithm = f.string("algorithm", OptimizerSpec{}.algorithm);
  s.optimizer.budget = f.integer_in("budget", 1, 1000000, 60);
  s.optimizer.wall_time_s = f.number_in("wall_time_s", 0, 1e7, 0);
  s.optimizer.tolerance = f.number_in("tolerance", 0, 1, 1e-3, true);
  s.optimizer.initial_step = f.number_in("initial_step", 0.001, 1, 0.1);
  f.finish();
}

struct Section {
  const char* key;
  bool required;
  void (*read)(Fields& f, Scenario& s, const std::filesystem::path& dir);
};
// The top-level sections in the order of docs/scenario.md. Each reader checks its own keys
// (Fields::finish); what spans sections (the alignment reference point is the grasp's) follows them.
constexpr Section kSections[] = {
    {"object", true, read_object},
    {"fixture", false, read_fixture},
    {"material", false, read_material},
    {"gripper", true, read_gripper},
    {"fingers", true, read_fingers},
    {"grasp", true, read_grasp},
    {"protocol", false, read_protocol},
    {"contact", false, read_contact},
    {"alignment", false, read_alignment},
    {"quality", false, read_quality},
    {"experiments", false, read_experiments},
    {"engine", false, read_engine},
    {"optimizer", false, read_optimizer},
};

}  // namespace

Scenario parse_scenario(const std::string& text, const std::filesystem::path& file) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(yaml::location(file, e.mark) + ": not valid YAML: " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull()) throw InputError(file.string() + ": the scenario file is empty");
  if (!root.IsMap()) throw InputError(yaml::location(file, root.Mark()) + ": a scenario is a map of keys (name, object, gripper, …)");
  const std::filesystem::path dir = file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path();
  Scenario s;
  s.file = file;
  Fields top(root, "", file);
  s.name = top.string("name");
  s.description = top.string("description", "");
  s.seed = static_cast<std::uint64_t>(top.integer_in("seed", 0, 2147483647, 1));
  for (const Section& section : kSections) {
    if (!section.required && !top.has(section.key)) {
      top.node(section.key, false);
      continue;
    }
    Fields f = top.map(section.key);
    section.read(f, s, dir);
  }
  // d_lin of Eq. 2 and A_p are measured at this point of the object (alignment_criterion.hpp)
  s.alignment.p_OR = s.alignment.reference == "grasp_point" ? Vec3(s.X_OT_nominal.translation()) : Vec3(Vec3::Zero());
  top.finish();
  return s;
}

SectionNode parse_section(const std::string& yaml_text, const std::filesystem::path& file) {
  try {
    return section_node(YAML::Load(yaml_text), file);
  } catch (const YAML::Exception& e) {
    throw InputError(yaml::location(file, e.mark) + ": " + e.msg);
  }
}

Scenario load_scenario(const std::filesystem::path& file) { return parse_scenario(read_file(file), file); }

}  // namespace ff
