#include "fingerforge/gripper_preset.hpp"

#include <cstdlib>
#include <sstream>

#include "fingerforge/sdk/error.hpp"
#include "fingerforge/mesh_io.hpp"
#include "fingerforge/units.hpp"
#include "scenario_fields.hpp"
#include "yaml_fields.hpp"

namespace ff {

using yaml::Fields;
using namespace units;

namespace {

// `key: {value: V, source: ID}` (or {min:, max:, source:}): the number and where it came from.
std::string source_id(Fields& f, const GripperPreset& p) {
  const std::string id = f.string("source");
  if (id != "fingerforge" && !p.sources.count(id)) {
    std::string known = "fingerforge";
    for (const auto& [k, v] : p.sources) known += ", " + k;
    f.fail_key("source", "'" + id + "' is not one of this preset's sources (" + known + ")");
  }
  return id;
}

// Each entry of the list under `key` (absent: none) as its own Fields, with its index in the path.
template <typename F>
void for_each_entry(Fields& m, const std::string& key, const std::string& what, F&& read) {
  if (!m.has(key)) return;
  const YAML::Node list = m.node(key);
  if (!list.IsSequence()) m.fail(list, m.field(key), "a list of " + what + " expected");
  for (std::size_t i = 0; i < list.size(); ++i) {
    Fields f(list[i], m.field(key) + "[" + std::to_string(i) + "]", m.file());
    read(f);
  }
}

MountInterface read_mount(Fields& m) {
  MountInterface out;
  {
    Fields fl = m.map("flange");
    const auto x = fl.numbers("x_mm", 2), y = fl.numbers("y_mm", 2);
    if (!(x[1] > x[0])) fl.fail_key("x_mm", "[min, max] with max > min expected");
    if (!(y[1] > y[0])) fl.fail_key("y_mm", "[min, max] with max > min expected");
    out.flange_x_min_m = x[0] * kMmToM, out.flange_x_max_m = x[1] * kMmToM;
    out.flange_y_min_m = y[0] * kMmToM, out.flange_y_max_m = y[1] * kMmToM;
    out.flange_thickness_m = fl.number_in("thickness_mm", 0, 200, std::nullopt, true) * kMmToM;
    fl.finish();
  }
  auto inside_flange = [&](Fields& f, double x, double y, double r) {
    if (x - r < out.flange_x_min_m || x + r > out.flange_x_max_m || y - r < out.flange_y_min_m || y + r > out.flange_y_max_m)
    {
      std::ostringstream o;
      o << "the hole does not lie inside the flange (x " << out.flange_x_min_m * kMToMm << "…" << out.flange_x_max_m * kMToMm
        << " mm, y " << out.flange_y_min_m * kMToMm << "…" << out.flange_y_max_m * kMToMm << " mm)";
      f.fail_key("xy_mm", o.str());
    }
  };
  for_each_entry(m, "holes", "holes", [&](Fields& h) {
    MountHole hole;
    const auto xy = h.numbers("xy_mm", 2);
    hole.x_m = xy[0] * kMmToM, hole.y_m = xy[1] * kMmToM;
    hole.diameter_m = h.number_in("diameter_mm", 0, 100, std::nullopt, true) * kMmToM;
    if (h.has("counterbore")) {
      Fields cb = h.map("counterbore");
      hole.counterbore_diameter_m = cb.number_in("diameter_mm", 0, 100, std::nullopt, true) * kMmToM;
      hole.counterbore_depth_m = cb.number_in("depth_mm", 0, out.flange_thickness_m * kMToMm, std::nullopt, true) * kMmToM;
      if (hole.counterbore_diameter_m <= hole.diameter_m) cb.fail_key("diameter_mm", "a counterbore wider than its hole expected");
      if (hole.counterbore_depth_m >= out.flange_thickness_m)
        cb.fail_key("depth_mm", "a counterbore shallower than the flange expected (the screw needs material to clamp)");
      cb.finish();
    }
    hole.label = h.string("label", "");
    inside_flange(h, hole.x_m, hole.y_m, std::max(hole.diameter_m, hole.counterbore_diameter_m) / 2);
    h.finish({"counterbore"});
    out.holes.push_back(hole);
  });
  for_each_entry(m, "dowels", "dowel holes", [&](Fields& h) {
    DowelHole d;
    const auto xy = h.numbers("xy_mm", 2);
    d.x_m = xy[0] * kMmToM, d.y_m = xy[1] * kMmToM;
    d.diameter_m = h.number_in("diameter_mm", 0, 100, std::nullopt, true) * kMmToM;
    d.depth_m = h.number_in("depth_mm", 0, out.flange_thickness_m * kMToMm, std::nullopt, true) * kMmToM;
    d.label = h.string("label", "");
    inside_flange(h, d.x_m, d.y_m, d.diameter_m / 2);
    h.finish();
    out.dowels.push_back(d);
  });
  if (m.has("reference_faces")) {
    const YAML::Node list = m.node("reference_faces");
    if (!list.IsSequence()) m.fail(list, m.field("reference_faces"), "a list of sentences expected");
    for (const auto& n : list) out.reference_faces.push_back(n.as<std::string>());
  }
  out.min_wall_m = m.number_in("min_wall_mm", 0, 100, 1.5) * kMmToM;
  return out;
}

}  // namespace

GripperPreset load_gripper_preset(const std::filesystem::path& file) {
  const std::string text = read_file(file);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(yaml::location(file, e.mark) + ": not valid YAML: " + e.msg);
  }
  if (!root.IsMap()) throw InputError(file.string() + ": a gripper preset is a map of keys (name, stroke_mm, force_n, …)");
  GripperPreset p;
  p.file = file;
  Fields top(root, "", file);
  p.name = top.string("name");
  p.description = top.string("description", "");
  {
    Fields src = top.map("sources");
    for (const std::string& id : src.keys()) p.sources[id] = src.string(id);
    src.finish();
  }
  {
    Fields f = top.map("stroke_mm");
    p.stroke_m = f.number_in("value", 0, 1000, std::nullopt, true) * kMmToM;
    p.source_of["stroke_mm"] = source_id(f, p);
    f.finish();
  }
  {
    Fields f = top.map("force_n");
    p.force_min_N = f.number_in("min", 0, 1e5, 0.0);  // 0: not given
    p.force_max_N = f.number_in("max", p.force_min_N, 1e5);
    p.source_of["force_n"] = source_id(f, p);
    p.force_default_N = f.number_in("default", p.force_min_N, p.force_max_N, std::min(p.force_max_N, std::max(p.force_min_N, 50.0)));
    f.finish();
  }
  {
    Fields f = top.map("fingers");
    p.finger = read_shape(f.map("base"));
    p.tcp_depth_m = f.number_in("tcp_depth_mm", 0, 1000, 10.0) * kMmToM;
    p.finger_mass_kg = f.number_in("mass_g", 0, 1e5, 50.0, true) * kGToKg;
    p.source_of["fingers"] = source_id(f, p);
    f.finish();
  }
  if (top.has("mount")) {
    Fields m = top.map("mount");
    p.mount = read_mount(m);
    p.source_of["mount"] = source_id(m, p);
    m.finish({"holes", "dowels", "reference_faces"});
  } else {
    top.node("mount", false);
  }
  if (top.has("not_given")) {
    const YAML::Node list = top.node("not_given");
    if (!list.IsSequence()) top.fail(list, "not_given", "a list of sentences expected");
    for (const auto& n : list) p.not_given.push_back(n.as<std::string>());
  }
  if (!p.mount && p.not_given.empty())
    top.fail(root, "mount", "a preset without a mounting interface must say why under not_given");
  top.finish({"not_given", "mount"});
  return p;
}

std::vector<std::filesystem::path> gripper_preset_dirs() {
  std::vector<std::filesystem::path> dirs;
  if (const char* env = std::getenv("FINGERFORGE_GRIPPERS")) {
    std::stringstream ss(env);
    for (std::string d; std::getline(ss, d, ':');)
      if (!d.empty()) dirs.emplace_back(d);
  }
  dirs.emplace_back(FF_GRIPPERS_SOURCE_DIR);
  dirs.emplace_back(FF_GRIPPERS_INSTALL_DIR);
  return dirs;
}

std::map<std::string, std::filesystem::path> list_gripper_presets() {
  std::map<std::string, std::filesystem::path> out;
  for (const auto& dir : gripper_preset_dirs()) {
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(dir, ec))
      if (e.path().extension() == ".yaml" && !out.count(e.path().stem().string())) out[e.path().stem().string()] = e.path();
  }
  return out;
}

std::filesystem::path find_gripper_preset(const std::string& name_or_file) {
  const std::filesystem::path as_file(name_or_file);
  if (as_file.extension() == ".yaml" || name_or_file.find('/') != std::string::npos) {
    // a name the system refuses to look up is no preset file either, with the system's reason
    if (const std::string why = regular_file_problem(as_file); !why.empty())
      throw InputError("--gripper " + name_or_file + ": no such preset file" + (why == "does not exist" ? "" : ": " + why));
    return as_file;
  }
  const auto all = list_gripper_presets();
  if (const auto it = all.find(name_or_file); it != all.end()) return it->second;
  std::string names;
  for (const auto& [n, f] : all) names += (names.empty() ? "" : ", ") + n;
  throw InputError("--gripper " + name_or_file + ": no such gripper preset; known: " + (names.empty() ? "(none found)" : names) +
                   ", or the path of a preset file (see scenarios/grippers/custom.yaml)");
}

std::string gripper_urdf(const GripperPreset& p, double force_N) {
  // Each prismatic joint carries one finger's travel (half the stroke) and the grip force as
  // effort; the joints sit 10 mm either side of the base frame (docs/frames.md).
  std::ostringstream o;
  o.precision(9);
  const double travel = p.stroke_m / 2;
  o << "<?xml version=\"1.0\"?>\n"
    << "<!-- Generated by fingerforge from the gripper preset " << p.name << " (" << p.file.filename().string()
    << "): stroke " << p.stroke_m * kMToMm << " mm, grip force " << force_N
    << " N. The base link's frame is the finger mount plane (docs/frames.md). -->\n"
    << "<robot name=\"" << p.name << "\">\n"
    << "  <link name=\"base\">\n"
    << "    <inertial><mass value=\"0.5\"/><inertia ixx=\"1e-3\" iyy=\"1e-3\" izz=\"1e-3\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>\n"
    << "  </link>\n";
  for (const char* side : {"left", "right"}) {
    o << "  <link name=\"finger_" << side << "\">\n"
      << "    <inertial><mass value=\"" << p.finger_mass_kg
      << "\"/><inertia ixx=\"1e-5\" iyy=\"1e-5\" izz=\"1e-5\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>\n"
      << "  </link>\n";
  }
  for (const char* side : {"left", "right"}) {
    const bool left = side[0] == 'l';
    o << "  <joint name=\"finger_" << side << "_joint\" type=\"prismatic\">\n"
      << "    <parent link=\"base\"/><child link=\"finger_" << side << "\"/>\n"
      << "    <origin xyz=\"" << (left ? "-0.01" : "0.01") << " 0 0\" rpy=\"0 0 0\"/>\n"
      << "    <axis xyz=\"" << (left ? "1" : "-1") << " 0 0\"/>\n"
      << "    <limit lower=\"0\" upper=\"" << travel << "\" effort=\"" << force_N << "\" velocity=\"0.1\"/>\n"
      << "  </joint>\n";
  }
  o << "</robot>\n";
  return o.str();
}

}  // namespace ff
