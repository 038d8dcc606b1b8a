#include "session.hpp"

#include "fingerforge/engine_features.hpp"
#include "fingerforge/sdk/error.hpp"
#include "fingerforge/sdk/number_text.hpp"
#include "fingerforge/mesh_io.hpp"
#include "fingerforge/meshes.hpp"
#include "fingerforge/units.hpp"

namespace ff::cli {

using namespace units;

void add_finger_options(CLI::App& sub, SessionOptions& o) {
  sub.add_option("--method", o.method, "Finger method: pfo, ifm, or a fingers plugin's name (default: " +
                                           std::string(o.base_by_default ? "the base shapes" : "the scenario's fingers.method") + ")");
  sub.add_option("--param", o.params, "Finger parameter name=value in its unit (repeatable), e.g. --param depth=1.5");
  sub.add_option("--fingers", o.fingers_dir, "Use left.stl and right.stl from this folder (as written by fingerforge fingers)");
}

FingerChoice choose_fingers(const SessionOptions& o, const Scenario& s, const TriMesh& object) {
  FingerChoice c;
  if (!o.fingers_dir.empty()) {
    if (!o.method.empty() || !o.params.empty()) throw InputError("--fingers cannot be combined with --method or --param");
    const std::filesystem::path dir = o.fingers_dir;
    c.fingers.pair.left = read_mesh(dir / "left.stl").mesh;
    c.fingers.pair.right = read_mesh(dir / "right.stl").mesh;
    require_solid(c.fingers.pair.left, (dir / "left.stl").string());
    require_solid(c.fingers.pair.right, (dir / "right.stl").string());
    c.fingers.pair.description = "from " + dir.string();
    c.fingers.pair.method = "file";
    set_mounts(c.fingers.pair, s);
    return c;
  }
  const std::string method = !o.method.empty() ? o.method : o.base_by_default && o.params.empty() ? "" : s.fingers.method;
  if (method.empty() || method == "base") {
    if (!o.params.empty()) throw InputError("--param needs a finger method (--method pfo|ifm)");
    c.fingers.pair = base_fingers(s);
    return c;
  }
  c.method = load_finger_method(Registry::global(), s, method);
  c.values = parse_param_terms(o.params);
  c.fingers = generate_fingers(*c.method, s, object, c.values);
  return c;
}

void add_session_options(CLI::App& sub, SessionOptions& o, bool fingers) {
  sub.add_option("SCENARIO", o.scenario, "Scenario YAML file")->required();
  if (fingers) add_finger_options(sub, o);
  sub.add_option("--engine", o.engine, "Physics engine plugin (default: the scenario's engine.name)");
  sub.add_option("--engine-set", o.engine_set, "Engine setting key=value (repeatable), over the scenario's");
  add_alignment_weights_option(sub, o);
  sub.add_option("--threads", o.threads, "Threads for grasp batches (default: all cores)")->check(CLI::NonNegativeNumber);
  sub.add_option("--seed", o.seed, "Random seed (default: the scenario's)")->check(CLI::NonNegativeNumber);
}

void add_alignment_weights_option(CLI::App& sub, SessionOptions& o) {
  sub.add_option("--alignment-weights", o.alignment_weights,
                 "Weights of the alignment test: paper (the scenario's w_lin, w_ang) or code (1/mm and 1/deg, the "
                 "paper's group's public code); default: the scenario's alignment.weights")
      ->check(CLI::IsMember({"paper", "code"}));
}

Session::Session(const SessionOptions& o) : scenario(load_checked_scenario(o.scenario)), object(load_solid(scenario.object.mesh, "object")) {
  if (!o.alignment_weights.empty()) scenario.alignment.weights = o.alignment_weights;
  engine_name = o.engine.empty() ? engine_name_of(scenario) : o.engine;
  engine_settings = o.engine.empty() || o.engine == engine_name_of(scenario) ? scenario.engine.settings
                                                                        : std::map<std::string, std::string>{};
  for (const std::string& kv : o.engine_set) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("--engine-set '" + kv + "': key=value expected");
    engine_settings[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  engine = Registry::global().create<Engine>(engine_name);
  require_engine_features(Registry::global().require(PluginKind::Engine, engine_name), grasp_protocol_features(),
                          "the grasp protocol");
  threads = o.threads;
  seed = o.seed >= 0 ? static_cast<std::uint64_t>(o.seed) : scenario.seed;
  choice = choose_fingers(o, scenario, object);
  use_fingers(choice.fingers.pair);
}

void Session::use_fingers(FingerPair fingers) {
  model = std::make_shared<const GraspModel>(compile_model(scenario, std::move(fingers), &object));
  simulator = std::make_unique<GraspSimulator>(*engine, model, engine_settings);
}

Pose parse_offset(const std::string& text) {
  Vec3 p = Vec3::Zero(), w = Vec3::Zero();
  for (const std::string& term : comma_list(text)) {
    const auto eq = term.find('=');
    const std::string key = term.substr(0, eq);
    const std::optional<double> parsed = eq == std::string::npos ? std::nullopt : parse_number(term.substr(eq + 1));
    const double v = parsed.value_or(0);
    if (!parsed)
      throw InputError("--offset '" + term + "': axis=value expected, axis one of x y z (mm) thx thy thz (deg)");
    if (key == "x") p.x() = v * kMmToM;
    else if (key == "y") p.y() = v * kMmToM;
    else if (key == "z") p.z() = v * kMmToM;
    else if (key == "thx") w.x() = v * kDegToRad;
    else if (key == "thy") w.y() = v * kDegToRad;
    else if (key == "thz") w.z() = v * kDegToRad;
    else throw InputError("--offset '" + term + "': unknown axis '" + key + "'; x y z (mm) thx thy thz (deg) expected");
  }
  return offset_pose(p, w);
}

nlohmann::json record_json(const GraspRecord& r, const Session& s) {
  nlohmann::json contacts = nlohmann::json::array();
  for (const Contact& c : r.contacts_at_hold)
    contacts.push_back({{"body_a", c.body_a}, {"body_b", c.body_b}, {"p_W_mm", mm3(c.p_W)},
                        {"n_W", {c.n_W.x(), c.n_W.y(), c.n_W.z()}}, {"depth_mm", c.depth_m * kMToMm},
                        {"f_a_W_n", {c.f_a_W.x(), c.f_a_W.y(), c.f_a_W.z()}}});
  return {{"outcome", to_string(r.outcome)},
          {"reason", r.reason},
          {"pose_error_mm", r.error_mm},
          {"pose_error_deg", r.error_deg},
          {"X_TO_final", pose_json(r.X_TO_final)},
          {"X_OT_grasp", pose_json(r.X_OT_grasp)},
          {"contacts_at_hold", contacts},
          {"steps", r.steps},
          {"sim_time_s", r.sim_time_s},
          {"wall_ms", r.wall_ms},
          {"engine", s.engine_name},
          {"contact_handling", s.engine->contact_handling()}};
}

void print_record(const GraspRecord& r) {
  std::printf("outcome: %s%s%s\n", to_string(r.outcome), r.reason.empty() ? "" : ": ",
              r.reason.empty() ? "" : r.reason.substr(r.reason.find(':') == std::string::npos ? 0 : 0).c_str());
  std::printf("  pose error %.3f mm, %.3f deg; %zu finger-object contacts at hold\n", r.error_mm, r.error_deg,
              r.contacts_at_hold.size());
  std::printf("  %ld steps, %.3f s simulated, %.1f ms wall\n", r.steps, r.sim_time_s, r.wall_ms);
}

}  // namespace ff::cli
