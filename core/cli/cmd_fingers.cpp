// `fingerforge fingers SCENARIO [--method pfo|ifm] [--param k=v ...] -o DIR`: generates a
// finger pair and writes it printable: left.stl and right.stl (binary, mm, outward normals)
// and fingers.json (parameters, volumes, bounding boxes, thinnest wall, mount frames).
#include <filesystem>

#include "common.hpp"
#include "fingerforge/sdk/error.hpp"
#include "fingerforge/finger_mount.hpp"
#include "fingerforge/sdk/fingers.hpp"
#include "fingerforge/gripper_preset.hpp"
#include "fingerforge/printability.hpp"
#include "fingerforge/mesh_io.hpp"
#include "fingerforge/meshes.hpp"
#include "fingerforge/units.hpp"
#include "fingers_json.hpp"
#include "report_json.hpp"
#include "session.hpp"

namespace ff::cli {

using namespace units;

nlohmann::json finger_pair_json(const GeneratedFingers& g, const Scenario& s) {
  nlohmann::json fingers = nlohmann::json::object();
  for (Side side : {Side::Left, Side::Right}) {
    const TriMesh& m = g.pair.mesh(side);
    const PrintCheck& c = side == Side::Left ? g.left_check : g.right_check;
    const Aabb b = bounding_box(m);
    const double mount_z = side == Side::Left ? g.pair.mount_z_left_m : g.pair.mount_z_right_m;
    fingers[to_string(side)] = {
        {"file", std::string(to_string(side)) + ".stl"},
        {"triangles", m.triangle_count()},
        {"volume_mm3", signed_volume(m) * 1e9},
        {"bbox_min_mm", mm3(b.min)},
        {"bbox_max_mm", mm3(b.max)},
        {"min_wall_mm", c.min_wall_m * kMToMm},
        {"closed", c.topology.closed()},
        {"consistently_oriented", c.topology.consistently_oriented()},
        {"self_intersections", c.self_intersections},
        {"degenerate_triangles", c.topology.degenerate_triangles},
        // The finger is bolted on at its back end: the plane z_F = mount_z, normal −z_F.
        {"mount", {{"plane_z_mm", mount_z * kMToMm}, {"normal", {0, 0, -1}}, {"X_TF_open", pose_json(X_TF_open(s, side))}}},
    };
    if (g.clearance) {
      const FingerClearance& c = side == Side::Left ? g.clearance->left : g.clearance->right;
      fingers[to_string(side)]["closed_clearance"] = {
          {"distance_mm", c.distance_m * kMToMm},
          {"intersects", c.intersects},
          {"overlap_mm", c.overlap_m * kMToMm},
          {"play_mm", c.play_m ? nlohmann::json(*c.play_m * kMToMm) : nlohmann::json(nullptr)},
          {"p_TO_nearest_mm", mm3(c.p_TO_nearest)},
          {"p_TF_nearest_mm", mm3(c.p_TF_nearest)},
      };
    }
  }
  return {{"method", g.pair.method},
          {"parameters", g.pair.params},
          {"description", g.pair.description},
          {"frame", "finger frame: inner face x=0, body x<0, tip z=0, mount at z=-length (docs/frames.md)"},
          {"tcp_depth_mm", g.pair.tcp_depth_m * kMToMm},
          {"min_wall_required_mm", s.fingers.min_wall_m * kMToMm},
          {"closed_pose", g.clearance ? nlohmann::json{{"travel_mm", g.clearance->travel_m * kMToMm},
                                                       {"X_TO", pose_json(g.clearance->X_TO)},
                                                       {"measured_by", "FCL exact mesh distance (OBBRSS trees)"}}
                                      : nlohmann::json(nullptr)},
          {"fingers", fingers}};
}

namespace {

nlohmann::json mount_json(const MountInterface& m, const MountCheck& left, const MountCheck& right) {
  nlohmann::json holes = nlohmann::json::array(), dowels = nlohmann::json::array();
  for (const MountHole& h : m.holes)
    holes.push_back({{"xy_mm", {h.x_m * kMToMm, h.y_m * kMToMm}},
                     {"diameter_mm", h.diameter_m * kMToMm},
                     {"counterbore_diameter_mm", h.counterbore_diameter_m * kMToMm},
                     {"counterbore_depth_mm", h.counterbore_depth_m * kMToMm},
                     {"label", h.label}});
  for (const DowelHole& d : m.dowels)
    dowels.push_back({{"xy_mm", {d.x_m * kMToMm, d.y_m * kMToMm}},
                      {"diameter_mm", d.diameter_m * kMToMm},
                      {"depth_mm", d.depth_m * kMToMm},
                      {"label", d.label}});
  auto walls = [](const MountCheck& c) {
    nlohmann::json j = nlohmann::json::object();
    for (const HoleWall& w : c.walls) j[w.what] = w.min_wall_m * kMToMm;
    return j;
  };
  return {{"frame", "finger frame; holes along z_F from the mount face; flange from the mount face towards the tip"},
          {"flange", {{"x_mm", {m.flange_x_min_m * kMToMm, m.flange_x_max_m * kMToMm}},
                      {"y_mm", {m.flange_y_min_m * kMToMm, m.flange_y_max_m * kMToMm}},
                      {"thickness_mm", m.flange_thickness_m * kMToMm}}},
          {"holes", holes},
          {"dowels", dowels},
          {"reference_faces", m.reference_faces},
          {"min_wall_required_mm", m.min_wall_m * kMToMm},
          {"wall_around_holes_mm", {{"left", walls(left)}, {"right", walls(right)}}}};
}

}  // namespace

GeneratedFingers mounted_fingers(const GeneratedFingers& g, const Scenario& s, nlohmann::json* mount_report) {
  const GripperPreset* preset = s.gripper.preset.get();
  if (!preset || !preset->mount) return g;
  GeneratedFingers out = g;
  MountCheck checks[2];
  for (Side side : {Side::Left, Side::Right}) {
    const double mount_z = side == Side::Left ? g.pair.mount_z_left_m : g.pair.mount_z_right_m;
    TriMesh& m = side == Side::Left ? out.pair.left : out.pair.right;
    m = mount_finger(m, mount_z, *preset->mount);
    PrintCheck& c = side == Side::Left ? out.left_check : out.right_check;
    c = check_printable(m, s.fingers.wall_check_cell_m);
    MountCheck& mc = checks[side == Side::Left ? 0 : 1];
    mc = check_mount(m, mount_z, *preset->mount);
    std::string problems = c.topology.closed() && c.topology.consistently_oriented() && c.self_intersections == 0
                               ? "" : "mount: the mounted finger is not a clean solid\n";
    problems += mc.problems(preset->mount->min_wall_m);
    if (!problems.empty())
      throw InvalidDesign(std::string(to_string(side)) + " finger with the " + preset->name + " mount (" +
                          preset->file.string() + "): " + problems);
  }
  if (mount_report) *mount_report = mount_json(*preset->mount, checks[0], checks[1]);
  return out;
}

nlohmann::json write_finger_files(const GeneratedFingers& generated, const Scenario& s, const std::filesystem::path& dir) {
  nlohmann::json mount;
  const GeneratedFingers g = mounted_fingers(generated, s, &mount);
  nlohmann::json report = finger_pair_json(g, s);
  if (const GripperPreset* p = s.gripper.preset.get()) {
    report["gripper_preset"] = {{"name", p->name}, {"file", p->file.string()}, {"description", p->description}};
    report["mount_interface"] = p->mount ? mount : nlohmann::json(nullptr);
    if (!p->mount) report["mount_interface_not_given"] = p->not_given;
  }
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw RuntimeError(dir.string() + ": cannot create the output folder (" + ec.message() + ")");
  write_stl(dir / "left.stl", g.pair.left, "fingerforge left finger " + g.pair.method);
  write_stl(dir / "right.stl", g.pair.right, "fingerforge right finger " + g.pair.method);
  write_file_atomic(dir / "fingers.json", report.dump(2) + "\n");
  return report;
}

Command add_fingers_command(CLI::App& app) {
  auto* sub = app.add_subcommand("fingers", "Generate a finger pair and write printable STL files and fingers.json");
  auto opt = std::make_shared<SessionOptions>();
  auto out = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  sub->add_option("SCENARIO", opt->scenario, "Scenario YAML file")->required();
  add_finger_options(*sub, *opt);
  sub->add_option("-o,--output", *out, "Folder to write left.stl, right.stl and fingers.json into")->required();
  sub->add_flag("--json", *json, "Print fingers.json on stdout too");
  return {sub, [=] {
            const Scenario s = load_checked_scenario(opt->scenario);
            const TriMesh object = load_solid(s.object.mesh, "object");
            const FingerChoice choice = choose_fingers(*opt, s, object);
            GeneratedFingers g = choice.fingers;
            if (!choice.method) {  // base shapes: still checked like generated ones
              g.left_check = check_printable(g.pair.left, s.fingers.wall_check_cell_m);
              g.right_check = check_printable(g.pair.right, s.fingers.wall_check_cell_m);
            }
            const std::filesystem::path dir = *out;
            nlohmann::json report = write_finger_files(g, s, dir);
            const CaptureAnalysis capture = analyze_capture(compile_model(s, g.pair, &object));
            report["capture"] = capture_json(capture);
            if (*json) {
              std::cout << report.dump(2) << '\n';
            } else {
              std::printf("%s\n", g.pair.description.c_str());
              for (Side side : {Side::Left, Side::Right}) {
                const auto& f = report["fingers"][to_string(side)];
                std::printf("  %-5s %6zu triangles, %8.1f mm^3, thinnest wall %.2f mm -> %s\n", to_string(side),
                            f["triangles"].get<std::size_t>(), f["volume_mm3"].get<double>(), f["min_wall_mm"].get<double>(),
                            (dir / f["file"].get<std::string>()).c_str());
              }
              print_capture(capture);
            }
            return kExitOk;
          }};
}

}  // namespace ff::cli
