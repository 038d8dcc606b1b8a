// `fingerforge init PART.stl|.obj|.scad --gripper NAME [--mass-g M | --density G_CM3] -o DIR`:
// a complete scenario folder from a part alone. It finds how the part rests on a flat plate
// (stable poses), where the gripper can pinch it from above (antipodal proposals), simulates each
// proposal with the preset's base fingers under the scenario's perturbation, and writes the best
// as the nominal grasp. DIR gets scenario.yaml (every choice explained in comments), part.stl,
// fixture.stl, gripper.urdf and gripper.yaml (the preset); it is written into a temporary folder
// and renamed into place only once the scenario has been read back by the scenario parser.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <random>
#include <sstream>

#include "common.hpp"
#include "fingerforge/sdk/error.hpp"
#include "fingerforge/evaluation.hpp"
#include "fingerforge/gripper_preset.hpp"
#include "fingerforge/mesh_io.hpp"
#include "fingerforge/meshes.hpp"
#include "fingerforge/part_setup.hpp"
#include "fingerforge/units.hpp"
#include "fingerforge/finger_design.hpp"
#include "fingerforge/registry.hpp"
#include "report_json.hpp"
#include "session.hpp"

namespace ff::cli {

using namespace units;

namespace {

struct InitOptions {
  std::string part, gripper, out, engine = kDefaultEngine;
  double mass_g = 0, density_g_cm3 = 0, mu = 0.4, force_n = 0;
  int pose = 1, grasp = 1, candidates = 4, grasps = 8, threads = 0;
  long seed = 1;
};

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", std::abs(v) < 5e-10 ? 0.0 : v);
  return b;
}

std::string pose_yaml(const Pose& X) {
  const Vec3 p = X.translation() * kMToMm, r = rpy_from_rotation(X.linear()) * kRadToDeg;
  return "{xyz_mm: [" + num(p.x()) + ", " + num(p.y()) + ", " + num(p.z()) + "], rpy_deg: [" + num(r.x()) + ", " +
         num(r.y()) + ", " + num(r.z()) + "]}";
}

// What the sweeps and the perturbation are sized from, and the numbers chosen.
struct Sizing {
  double position_mm = 2, angle_deg = 5;
  double x_mm = 2, x_step = 1, y_mm = 2, y_step = 1, thz_deg = 10, thz_step = 5;
};

double round_half(double v) { return std::max(0.5, std::round(v * 2) / 2); }

Sizing size_experiments(const GraspProposal& g, const TriMesh& part_W, double open_gap_m) {
  Sizing s;
  // The part's extent across the pads (y_T): perturbations scale with what the fingers hold.
  const Vec3 e = Vec3::UnitZ().cross(g.d_W);
  double lo = 1e9, hi = -1e9;
  for (const Vec3& v : part_W.vertices) lo = std::min(lo, e.dot(v)), hi = std::max(hi, e.dot(v));
  const double across_mm = (hi - lo) * kMToMm, width_mm = g.width_m * kMToMm;
  const double slack_mm = (open_gap_m - g.width_m) * kMToMm / 2;  // each finger's room beside the part
  s.position_mm = std::clamp(round_half(0.1 * std::min(width_mm, across_mm)), 0.5, 3.0);
  s.x_mm = std::clamp(round_half(std::min(0.2 * width_mm, slack_mm - 0.5)), 0.5, 6.0);
  s.x_step = round_half(s.x_mm / 3);
  s.y_mm = std::clamp(round_half(0.2 * across_mm), 0.5, 6.0);
  s.y_step = round_half(s.y_mm / 3);
  return s;
}

struct Candidate {
  GraspProposal g;
  Pose X_OT;
  double S = 0, A = 0;
  std::string outcomes;
};

struct ScenarioText {
  std::string part_note, pose_note, grasp_note, gripper_note;
  double mass_g = 0, mu = 0.4, force_n = 50, stroke_mm = 0, tcp_depth_mm = 10;
  FingerShape finger;
  Pose X_WO, X_OT;
  Sizing sizing;
  int evaluation_grasps = 20;
  std::string engine = kDefaultEngine;
  long seed = 1;
};

std::string shape_yaml(const FingerShape& f) {
  if (f.kind == FingerShape::Kind::Round)
    return "{shape: round, diameter_mm: " + num(f.thickness_m * kMToMm) + ", length_mm: " + num(f.length_m * kMToMm) + "}";
  return "{shape: block, size_mm: [" + num(f.thickness_m * kMToMm) + ", " + num(f.width_m * kMToMm) + ", " +
         num(f.length_m * kMToMm) + "]}";
}

std::string scenario_yaml(const std::string& name, const ScenarioText& t) {
  std::ostringstream o;
  o << "# Written by `fingerforge init` (" << g_command_line << ").\n"
    << "# Every value below is explained; docs/scenario.md describes each field, docs/init.md how init chose them.\n"
    << "name: " << name << "\n"
    << "description: " << name << " on a plate, pinched from above (fingerforge init)\n"
    << "seed: " << t.seed << "\n"
    << "object:\n"
    << "  mesh: part.stl   # " << t.part_note << "\n"
    << "  mass_g: " << num(t.mass_g) << "\n"
    << "  # " << t.pose_note << "\n"
    << "  pose: " << pose_yaml(t.X_WO) << "\n"
    << "fixture:\n"
    << "  mesh: fixture.stl   # a flat plate under the part, top face at z = 0, 20 mm wider than the part each side\n"
    << "material:\n"
    << "  friction_finger_object: " << num(t.mu) << "\n"
    << "gripper:\n"
    << "  # " << t.gripper_note << "\n"
    << "  urdf: gripper.urdf   # generated from the preset: stroke and force as below\n"
    << "  preset: gripper.yaml   # the preset itself, with its sources; the printed fingers get its mount\n"
    << "  stroke_mm: " << num(t.stroke_mm) << "\n"
    << "  force_n: " << num(t.force_n) << "\n"
    << "fingers:\n"
    << "  base:   # the preset's printed finger base shape\n"
    << "    left:  " << shape_yaml(t.finger) << "\n"
    << "    right: " << shape_yaml(t.finger) << "\n"
    << "  tcp_depth_mm: " << num(t.tcp_depth_mm) << "\n"
    << "  method: ifm   # imprint fingers: the paper's quick set-up (10-20 minutes there)\n"
    << "# " << t.grasp_note << "\n"
    << "grasp:\n"
    << "  nominal: " << pose_yaml(t.X_OT) << "\n"
    << "quality:\n"
    << "  # the search maximizes the share of grasps that end aligned (Q breaks ties); paper: the paper's Q,\n"
    << "  # which can prefer flat fingers that hold but do not centre (docs/quality.md)\n"
    << "  objective: aligned\n"
    << "  # perturbation: 10 % of the smaller of the part's width between the pads and its extent across them,\n"
    << "  # 0.5-3 mm; 5 degrees. " << t.evaluation_grasps << " grasps per design evaluation and the budget below keep\n"
    << "  # STL-to-fingers within about 5 minutes on 2 cores (docs/init.md); raise both for a better optimum.\n"
    << "  evaluation: {grasps: " << t.evaluation_grasps << ", position_mm: " << num(t.sizing.position_mm)
    << ", angle_deg: " << num(t.sizing.angle_deg) << "}\n"
    << "experiments:\n"
    << "  # sweeps: x (closing axis) up to 20 % of the width, within the fingers' room beside the part; y (across\n"
    << "  # the pads) 20 % of the part's extent there; thz (about the approach axis) +-10 degrees\n"
    << "  sweeps:\n"
    << "    x_mm: {min: " << num(-t.sizing.x_mm) << ", step: " << num(t.sizing.x_step) << ", max: " << num(t.sizing.x_mm) << "}\n"
    << "    y_mm: {min: " << num(-t.sizing.y_mm) << ", step: " << num(t.sizing.y_step) << ", max: " << num(t.sizing.y_mm) << "}\n"
    << "    thz_deg: {min: " << num(-t.sizing.thz_deg) << ", step: " << num(t.sizing.thz_step) << ", max: " << num(t.sizing.thz_deg)
    << "}\n"
    << "optimizer:\n"
    << "  budget: 10   # evaluations of a design run (see the quality comment above)\n"
    << "engine:\n"
    << "  name: " << t.engine << "\n";
  return o.str();
}

TriMesh plate_under(const TriMesh& part_W) {
  const Aabb b = bounding_box(part_W);
  const double margin = 0.02, thick = 0.01;
  const Vec3 half(0.5 * b.size().x() + margin, 0.5 * b.size().y() + margin, thick / 2);
  return make_box_mesh(half, Pose(Eigen::Translation3d(b.center().x(), b.center().y(), -thick / 2)));
}

int run_init(const InitOptions& o) {
  const std::filesystem::path part_file = o.part, out = o.out;
  if (std::filesystem::exists(out) && !std::filesystem::is_empty(out))
    throw InputError(out.string() + ": the output folder exists and is not empty; init writes a new scenario folder");
  TriMesh part = load_solid(part_file, "part");
  const GripperPreset preset = load_gripper_preset(find_gripper_preset(o.gripper));
  if (o.mass_g > 0 && o.density_g_cm3 > 0) throw InputError("--mass-g and --density: give one of them");
  const double volume_m3 = signed_volume(part);
  const double density = o.density_g_cm3 > 0 ? o.density_g_cm3 : 2.70;  // g/cm³
  const double mass_kg = o.mass_g > 0 ? o.mass_g * kGToKg : density * 1000 * volume_m3;
  const std::string mass_note = o.mass_g > 0 ? "given (--mass-g)"
                                             : "= volume " + num(volume_m3 * 1e6) + " cm^3 x density " + num(density) + " g/cm^3" +
                                                   (o.density_g_cm3 > 0 ? " (--density)" : " (aluminium, assumed: give --mass-g or --density)");
  const MassProperties mp = mass_properties(part, mass_kg);

  // 1. How it rests.
  const std::vector<StablePose> poses = stable_poses(part, mp.p_com);
  if (poses.empty())
    throw InputError(part_file.string() + ": no stable resting pose (the part's convex hull is flat or degenerate)");
  std::printf("%s: %zu triangles, %.1f x %.1f x %.1f mm, %.1f g (%s)\n", part_file.c_str(), part.triangle_count(),
              bounding_box(part).size().x() * kMToMm, bounding_box(part).size().y() * kMToMm,
              bounding_box(part).size().z() * kMToMm, mass_kg * kKgToG, mass_note.c_str());
  std::printf("stable resting poses on a flat plate (quasi-static probability):\n");
  for (std::size_t i = 0; i < poses.size() && i < 8; ++i)
    std::printf("  %s%zu  p = %.3f  resting on the face with normal [%.3f %.3f %.3f] (part frame), centre of mass %.1f mm inside its edge\n",
                static_cast<int>(i) + 1 == o.pose ? "*" : " ", i + 1, poses[i].probability, poses[i].n_O.x(), poses[i].n_O.y(),
                poses[i].n_O.z(), poses[i].margin_m * kMToMm);
  if (poses.size() > 8) std::printf("  … %zu more\n", poses.size() - 8);
  if (o.pose < 1 || o.pose > static_cast<int>(poses.size()))
    throw InputError("--pose " + std::to_string(o.pose) + ": the part has " + std::to_string(poses.size()) + " stable poses (1-" +
                     std::to_string(poses.size()) + ")");
  const StablePose& rest = poses[o.pose - 1];
  TriMesh part_W = part;
  transform(part_W, rest.X_WO);
  const Vec3 com_W = rest.X_WO * mp.p_com;

  // 2. Where to pinch it.
  ProposalSettings ps;
  ps.mu = o.mu;
  ps.stroke_m = preset.stroke_m;
  ps.finger = preset.finger;
  ps.tcp_depth_m = preset.tcp_depth_m;
  ProposalStats stats;
  const std::vector<GraspProposal> proposals = grasp_proposals(part_W, com_W, ps, o.candidates, 0.25 * bounding_box(part).size().norm(), &stats);
  if (proposals.empty()) {
    std::ostringstream m;
    m << part_file.string() << ": no top-down pinch fits " << preset.name << " (stroke " << num(preset.stroke_m * kMToMm)
      << " mm) on resting pose " << o.pose << ": of " << stats.lines << " closing lines through the part, "
      << stats.not_antipodal << " not antipodal at mu " << num(o.mu) << ", " << stats.too_wide << " wider than the stroke allows, "
      << stats.fixture << " too near the fixture for the fingertips, " << stats.blocked << " blocked for the fingers";
    if (stats.narrowest_antipodal_m > 0 && stats.narrowest_antipodal_m + 2 * ps.clearance_m > preset.stroke_m)
      m << "; the part is too big for the stroke: its narrowest antipodal pinch is " << num(stats.narrowest_antipodal_m * kMToMm)
        << " mm, the gripper opens " << num(preset.stroke_m * kMToMm) << " mm (less 2 mm clearance each side)";
    throw InputError(m.str());
  }

  // 3. Each proposal simulated with the preset's base fingers, in a scratch folder.
  const std::filesystem::path tmp = out.parent_path() / (out.filename().string() + ".init-tmp");
  std::filesystem::remove_all(tmp);
  std::filesystem::create_directories(tmp);
  struct Cleanup {
    std::filesystem::path p;
    ~Cleanup() { std::error_code ec; std::filesystem::remove_all(p, ec); }
  } cleanup{tmp};
  write_stl(tmp / "part.stl", part, "fingerforge init: " + part_file.filename().string());
  write_stl(tmp / "fixture.stl", plate_under(part_W), "fingerforge init: plate");
  const double force_n = o.force_n > 0 ? o.force_n : preset.force_default_N;
  write_file_atomic(tmp / "gripper.urdf", gripper_urdf(preset, force_n));
  write_file_atomic(tmp / "gripper.yaml", read_file(preset.file));

  ScenarioText t;
  t.part_note = "the part as read from " + part_file.filename().string() + ", in its own frame (mm)";
  t.mass_g = mass_kg * kKgToG;
  t.mu = o.mu;
  t.force_n = force_n;
  t.stroke_mm = preset.stroke_m * kMToMm;
  t.finger = preset.finger;
  t.tcp_depth_mm = preset.tcp_depth_m * kMToMm;
  t.X_WO = rest.X_WO;
  t.engine = o.engine;
  t.seed = o.seed;
  t.gripper_note = preset.name + ": " + preset.description;
  {
    std::ostringstream n;
    n << "resting pose " << o.pose << " of " << poses.size() << " (probability " << num(rest.probability)
      << "): on the hull face with normal [" << num(rest.n_O.x()) << ", " << num(rest.n_O.y()) << ", " << num(rest.n_O.z())
      << "], centre of mass above the origin; `init --pose K` for another";
    t.pose_note = n.str();
  }
  const std::string name = part_file.stem().string();
  std::vector<Candidate> cands;
  std::printf("grasp proposals (antipodal at mu %s, within the stroke, reachable from above), each simulated %d times on %s with the base fingers:\n",
              num(o.mu).c_str(), o.grasps, o.engine.c_str());
  for (const GraspProposal& g : proposals) {
    Candidate c;
    c.g = g;
    c.X_OT = rest.X_WO.inverse() * g.X_WT;
    t.X_OT = c.X_OT;
    t.sizing = size_experiments(g, part_W, preset.stroke_m);
    t.grasp_note = "candidate";
    write_file_atomic(tmp / "scenario.yaml", scenario_yaml(name, t));
    SessionOptions so;
    so.scenario = (tmp / "scenario.yaml").string();
    so.engine = o.engine;
    so.threads = o.threads;
    so.base_by_default = true;
    Session session(so);
    session.scenario.quality.evaluation.grasps = o.grasps;
    session.scenario.quality.robustness.grasps = 0;
    const EvaluationSets sets = evaluation_sets(session.scenario, session.seed);
    const Evaluation e = evaluate_design(*session.simulator, sets, session.threads);
    c.S = e.quality.index.at("S");
    c.A = e.quality.index.at("A");
    c.outcomes = "nominal " + std::string(to_string(e.nominal.outcome));
    cands.push_back(c);
  }
  std::vector<std::size_t> order(cands.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return cands[a].S != cands[b].S ? cands[a].S > cands[b].S : cands[a].A > cands[b].A;
  });
  for (std::size_t r = 0; r < order.size(); ++r) {
    const Candidate& c = cands[order[r]];
    const Vec3 p = c.X_OT.translation() * kMToMm;
    std::printf("  %s%zu  S %.2f  A %.3f  width %.1f mm, closing [%.2f %.2f 0], TCP at [%.1f %.1f %.1f] mm (part frame), "
                "friction margin %.1f deg, centre of mass %.1f mm off the closing line, %s\n",
                static_cast<int>(r) + 1 == o.grasp ? "*" : " ", r + 1, c.S, c.A, c.g.width_m * kMToMm, c.g.d_W.x(), c.g.d_W.y(),
                p.x(), p.y(), p.z(), c.g.cone_margin_rad * kRadToDeg, c.g.com_offset_m * kMToMm, c.outcomes.c_str());
  }
  if (o.grasp < 1 || o.grasp > static_cast<int>(order.size()))
    throw InputError("--grasp " + std::to_string(o.grasp) + ": there are " + std::to_string(order.size()) + " proposals (1-" +
                     std::to_string(order.size()) + ")");
  const Candidate& best = cands[order[o.grasp - 1]];
  t.X_OT = best.X_OT;
  t.sizing = size_experiments(best.g, part_W, preset.stroke_m);
  {
    std::ostringstream n;
    n << "grasp proposal " << o.grasp << " of " << order.size() << ": S " << num(best.S) << ", A " << num(best.A)
      << " over " << o.grasps << " perturbed grasps with the base fingers; width " << num(best.g.width_m * kMToMm)
      << " mm; `init --grasp K` for another (ranked by S, then A)";
    t.grasp_note = n.str();
  }
  write_file_atomic(tmp / "scenario.yaml", scenario_yaml(name, t));
  const Scenario written = load_checked_scenario(tmp / "scenario.yaml");  // read back by the real parser before it is handed over
  // What the imprint fingers `design` starts from can correct, before any design run.
  std::optional<CaptureAnalysis> capture;
  std::string no_capture;
  try {
    const TriMesh part_mesh = load_solid(written.object.mesh, "object");
    const FingerMethod ifm = load_finger_method(Registry::global(), written, written.fingers.method);
    capture = analyze_capture(compile_model(written, generate_fingers(ifm, written, part_mesh, {}).pair, &part_mesh));
  } catch (const InvalidDesign& e) {
    no_capture = e.what();  // a design that cannot be made at its start: design says so too
  }
  if (std::filesystem::exists(out)) std::filesystem::remove(out);  // empty (checked above)
  if (!out.parent_path().empty()) std::filesystem::create_directories(out.parent_path());
  std::filesystem::rename(tmp, out);
  cleanup.p.clear();
  std::printf("wrote %s (part.stl, fixture.stl, gripper.urdf, gripper.yaml)\n", (out / "scenario.yaml").c_str());
  std::printf("the start of the design, imprint fingers at their start values:\n");
  if (capture) print_capture(*capture);
  else std::printf("  cannot be made: %s\n", no_capture.c_str());
  std::printf("next: fingerforge design %s -o %s\n", (out / "scenario.yaml").c_str(), (out / "design").c_str());
  return kExitOk;
}

}  // namespace

Command add_init_command(CLI::App& app) {
  auto* sub = app.add_subcommand("init", "Write a scenario folder for a part: resting pose, fixture, gripper, a simulated nominal grasp");
  auto o = std::make_shared<InitOptions>();
  sub->add_option("PART", o->part, "The part: .stl, .obj or .scad (mm)")->required();
  sub->add_option("--gripper", o->gripper, "Gripper preset name (scenarios/grippers) or preset file")->required();
  sub->add_option("--mass-g", o->mass_g, "The part's mass in g")->check(CLI::PositiveNumber);
  sub->add_option("--density", o->density_g_cm3, "The part's density in g/cm^3 (default 2.70, aluminium)")->check(CLI::PositiveNumber);
  sub->add_option("--mu", o->mu, "Friction finger-part (default 0.4)")->check(CLI::PositiveNumber);
  sub->add_option("--force", o->force_n, "Grip force in N (default: the preset's)")->check(CLI::PositiveNumber);
  sub->add_option("--pose", o->pose, "Use the K-th most probable resting pose (default 1)");
  sub->add_option("--grasp", o->grasp, "Use the K-th ranked grasp proposal (default 1)");
  sub->add_option("--candidates", o->candidates, "Grasp proposals to simulate (default 4)")->check(CLI::PositiveNumber);
  sub->add_option("--grasps", o->grasps, "Perturbed grasps per proposal (default 8)")->check(CLI::PositiveNumber);
  sub->add_option("--engine", o->engine, "Physics engine for the proposals and the scenario (default ode)");
  sub->add_option("--threads", o->threads, "Threads (default: all cores)")->check(CLI::NonNegativeNumber);
  sub->add_option("--seed", o->seed, "Seed of the scenario (default 1)")->check(CLI::NonNegativeNumber);
  sub->add_option("-o,--output", o->out, "The scenario folder to write (new or empty)")->required();
  return {sub, [o] { return run_init(*o); }};
}

}  // namespace ff::cli
