// fingerforge-bench: the benchmark table of tests/bench/run. Figures are measured side by side
// in one process and reported as ratios where a target is a ratio; nothing here is a pass/fail
// test (machines are shared and noisy), the table is what docs/performance.md quotes.
//
//   fingerforge-bench grasps   wall ms per grasp and steps per second, nominal grasps of every
//                              scenario and every engine, base and generated fingers
//   fingerforge-bench ifm      IFM generation time against object mesh size (1k … 100k triangles)
//   fingerforge-bench perturbed per engine, perturbed bracket and heatshield grasps with IFM fingers
//   fingerforge-bench overhead  the whole protocol against the engine stepping the same world alone
//   fingerforge-bench build     building a grasp's engine world, and resetting a kept one, against the grasp
//   fingerforge-bench reuse     a batch on worlds reset grasp after grasp against worlds built per grasp
//   fingerforge-bench parallel  a 200-grasp batch on 2 threads against 1
//   fingerforge-bench meshsize  time per grasp against the object's triangle count
//   fingerforge-bench bare      the speed target's ratio: a perturbed bracket IFM grasp on ODE
//                               against the same protocol on bare ODE with a box pinch
//
//   fingerforge-bench WHAT [N]  N: repeats (default 5); for perturbed and bare, grasps (default 20)
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "bare_ode.hpp"
#include "fingerforge/finger_design.hpp"
#include "fingerforge/grasp.hpp"
#include "fingerforge/grasp_sets.hpp"
#include "fingerforge/meshes.hpp"
#include "fingerforge/sdk/number_text.hpp"
#include "fingerforge/record_io.hpp"
#include "fingerforge/registry.hpp"

using namespace ff;
using Clock = std::chrono::steady_clock;

namespace {

// The engines benchmarked: FF_BENCH_ENGINES (comma-separated) if set, else every engine found
// except compliant-contact ones (Simbody takes seconds per grasp: a 200-grasp batch would take
// an hour; its figures are in docs/engines.md).
std::vector<std::string> bench_engines() {
  if (const char* env = std::getenv("FF_BENCH_ENGINES")) return comma_list(env);
  std::vector<std::string> out;
  for (const std::string& e : Registry::global().names(PluginKind::Engine))
    if (!Registry::global().require(PluginKind::Engine, e).has("compliant-contact")) out.push_back(e);
  return out;
}

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}
double p90(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(0.9 * v.size())) - 1)];
}

std::filesystem::path scenario_file(const std::string& name) {
  return std::filesystem::path(FF_SOURCE_DIR) / "scenarios" / name / "scenario.yaml";
}

int bench_grasps(int repeats) {
  std::printf("%-10s %-7s %-6s %8s %10s %10s %12s %8s\n", "scenario", "fingers", "engine", "grasps", "median_ms", "p90_ms",
              "steps_per_s", "outcome");
  for (const char* name : {"cube", "peg", "stlbox", "bracket", "heatshield"}) {
    const Scenario s = load_scenario(scenario_file(name));
    const TriMesh object = load_solid(s.object.mesh, "object");
    for (const std::string method : {"base", "ifm"}) {
      FingerPair fingers = base_fingers(s);
      if (method != "base") {
        const FingerMethod m = load_finger_method(Registry::global(), s, method);
        fingers = generate_fingers(m, s, object, {}).pair;
      }
      const auto model = std::make_shared<const GraspModel>(compile_model(s, fingers, &object));
      for (const std::string& engine_name : bench_engines()) {
        const auto engine = Registry::global().create<Engine>(engine_name);
        const GraspSimulator sim(*engine, model, engine_name == engine_name_of(s) ? s.engine.settings : std::map<std::string, std::string>{});
        sim.nominal_record();  // settle and nominal once, as every batch does
        std::vector<double> wall;
        long steps = 0;
        double total_ms = 0;
        std::string outcome;
        for (int i = 0; i < repeats; ++i) {
          const GraspRecord r = sim.run(s.X_OT_nominal);
          wall.push_back(r.wall_ms);
          steps += r.steps;
          total_ms += r.wall_ms;
          outcome = to_string(r.outcome);
        }
        std::printf("%-10s %-7s %-6s %8d %10.1f %10.1f %12.0f %8s\n", name, method.c_str(), engine_name.c_str(), repeats,
                    median(wall), p90(wall), steps / (total_ms / 1e3), outcome.c_str());
      }
    }
  }
  return 0;
}

// A closed UV sphere of radius r with about `triangles` triangles.
TriMesh sphere(double r, int triangles) {
  const int n = std::max(4, static_cast<int>(std::sqrt(triangles / 2.0)));
  TriMesh m;
  m.vertices.emplace_back(0, 0, -r);
  for (int i = 1; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double th = std::numbers::pi * i / n, ph = 2 * std::numbers::pi * j / n;
      m.vertices.emplace_back(r * std::sin(th) * std::cos(ph), r * std::sin(th) * std::sin(ph), -r * std::cos(th));
    }
  m.vertices.emplace_back(0, 0, r);
  auto v = [&](int i, int j) { return 1 + (i - 1) * n + (j % n); };
  const int top = static_cast<int>(m.vertices.size()) - 1;
  for (int j = 0; j < n; ++j) m.triangles.push_back({0, v(1, j + 1), v(1, j)});
  for (int i = 1; i + 1 < n; ++i)
    for (int j = 0; j < n; ++j) {
      m.triangles.push_back({v(i, j), v(i, j + 1), v(i + 1, j + 1)});
      m.triangles.push_back({v(i, j), v(i + 1, j + 1), v(i + 1, j)});
    }
  for (int j = 0; j < n; ++j) m.triangles.push_back({top, v(n - 1, j), v(n - 1, j + 1)});
  if (signed_volume(m) < 0) flip(m);
  return m;
}

GraspSimulator make_sim(const Engine& engine, const Scenario& s, const TriMesh& object, bool ifm,
                        const std::map<std::string, std::string>& settings = {}) {
  FingerPair fingers = base_fingers(s);
  if (ifm) fingers = generate_fingers(load_finger_method(Registry::global(), s, "ifm"), s, object, {}).pair;
  return GraspSimulator(engine, std::make_shared<const GraspModel>(compile_model(s, fingers, &object)), settings);
}

int bench_perturbed(int n) {
  std::printf("%-10s %-6s %8s %10s %10s %12s\n", "scenario", "engine", "grasps", "median_ms", "p90_ms", "steps_per_s");
  for (const char* name : {"bracket", "heatshield"}) {
    Scenario s = load_scenario(scenario_file(name));
    const TriMesh object = load_solid(s.object.mesh, "object");
    s.quality.evaluation.grasps = n;
    std::vector<Pose> grasps;
    for (const auto& g : perturbed_grasps(s.X_OT_nominal, s.quality.evaluation, s.seed)) grasps.push_back(g.X_OT);
    for (const std::string& e : bench_engines()) {
      const auto engine = Registry::global().create<Engine>(e);
      const GraspSimulator sim = make_sim(*engine, s, object, true);
      sim.nominal_record();
      std::vector<double> wall;
      long steps = 0;
      double total = 0;
      for (const auto& r : sim.run_batch(grasps, 1)) {
        wall.push_back(r.wall_ms);
        steps += r.steps;
        total += r.wall_ms;
      }
      std::printf("%-10s %-6s %8d %10.1f %10.1f %12.0f\n", name, e.c_str(), n, median(wall), p90(wall), steps / (total / 1e3));
    }
  }
  return 0;
}

// The framework overhead, like against like: the protocol runs on an engine wrapper that
// records every command it gives a world (base velocity, finger motor, poses, steps); the
// same worlds are then rebuilt and the recorded commands replayed with nothing else — no
// state reads, contact checks or classification. protocol / replay is the overhead (the
// recording itself is counted against the protocol).
struct Command {
  enum Kind { BaseVelocity, FingerMotor, FingerPosition, BodyPose, Step } kind;
  Vec3 v = Vec3::Zero(), w = Vec3::Zero();
  double a = 0, b = 0;
  int body = -1;
  Pose X = Pose::Identity();
};
// One grasp as its world saw it: the model it came from, the poses it was reset to, and every
// command the protocol gave it.
struct Recording {
  ModelDesc desc;
  std::vector<Pose> X_WB;
  std::vector<Command> commands;
};

class RecordingWorld final : public World {
 public:
  RecordingWorld(std::unique_ptr<World> w, const ModelDesc& d, std::deque<Recording>& out) : w_(std::move(w)), d_(d), out_(out) {}
  void reset(const std::vector<Pose>& X_WB) override {
    out_.push_back({d_, X_WB, {}});
    r_ = &out_.back();
    w_->reset(X_WB);
  }
  void set_base_velocity(const Vec3& v, const Vec3& w) override {
    record({Command::BaseVelocity, v, w});
    w_->set_base_velocity(v, w);
  }
  void set_finger_motor(double speed, double force) override {
    record({Command::FingerMotor, Vec3::Zero(), Vec3::Zero(), speed, force});
    w_->set_finger_motor(speed, force);
  }
  void set_finger_position(double q) override {
    record({Command::FingerPosition, Vec3::Zero(), Vec3::Zero(), q});
    w_->set_finger_position(q);
  }
  void set_body_pose(int body, const Pose& X) override {
    record({Command::BodyPose, Vec3::Zero(), Vec3::Zero(), 0, 0, body, X});
    w_->set_body_pose(body, X);
  }
  void step() override {
    record({Command::Step});
    w_->step();
  }
  BodyState body_state(int body) const override { return w_->body_state(body); }
  double finger_position(int side) const override { return w_->finger_position(side); }
  const std::vector<Contact>& contacts() const override { return w_->contacts(); }

 private:
  // a world used without a reset (the settling world) records from where it was made
  void record(const Command& c) {
    if (!r_) {
      out_.push_back({d_, d_.initial_poses(), {}});
      r_ = &out_.back();
    }
    r_->commands.push_back(c);
  }
  std::unique_ptr<World> w_;
  const ModelDesc& d_;
  std::deque<Recording>& out_;
  Recording* r_ = nullptr;
};

class RecordingModel final : public Model {
 public:
  RecordingModel(std::shared_ptr<const Model> m, std::deque<Recording>& out) : m_(std::move(m)), out_(out) {}
  const ModelDesc& desc() const override { return m_->desc(); }
  std::unique_ptr<World> make_world() const override { return std::make_unique<RecordingWorld>(m_->make_world(), m_->desc(), out_); }

 private:
  std::shared_ptr<const Model> m_;
  std::deque<Recording>& out_;
};

class RecordingEngine final : public Engine {
 public:
  explicit RecordingEngine(const Engine& e) : e_(e) {}
  std::map<std::string, std::string> default_settings() const override { return e_.default_settings(); }
  std::string contact_handling() const override { return e_.contact_handling(); }
  std::shared_ptr<const Model> compile(const ModelDesc& d) const override {
    return std::make_shared<RecordingModel>(e_.compile(d), recordings);
  }
  mutable std::deque<Recording> recordings;  // stable addresses for the worlds' pointers

 private:
  const Engine& e_;
};

// A recorded grasp on a world built for it, as every grasp was before worlds were reset
// (issue 18 item 3): compiled from its description, made, reset to its poses.
std::unique_ptr<World> built_world(const Engine& engine, const Recording& r) {
  std::unique_ptr<World> w = engine.build(r.desc);
  w->reset(r.X_WB);
  return w;
}

void replay(World& w, const Recording& r) {
  for (const Command& c : r.commands) switch (c.kind) {
      case Command::BaseVelocity: w.set_base_velocity(c.v, c.w); break;
      case Command::FingerMotor: w.set_finger_motor(c.a, c.b); break;
      case Command::FingerPosition: w.set_finger_position(c.a); break;
      case Command::BodyPose: w.set_body_pose(c.body, c.X); break;
      case Command::Step: w.step(); break;
    }
}

double replay_ms(const Engine& engine, const std::deque<Recording>& recordings) {
  const auto t0 = Clock::now();
  for (const Recording& r : recordings) replay(*built_world(engine, r), r);
  return ms_since(t0);
}

// For the cube and the bracket and each benchmarked engine: the engine, a recorder of the worlds
// it builds, and a simulator on the recorder whose settled pose is already cached (not part of a
// grasp). `body(name, engine_name, engine, recorder, sim, scenario)`.
template <class Body>
void for_each_recorded_setup(Body body) {
  for (const char* name : {"cube", "bracket"}) {
    const Scenario s = load_scenario(scenario_file(name));
    const TriMesh object = load_solid(s.object.mesh, "object");
    for (const std::string& e : bench_engines()) {
      const auto engine = Registry::global().create<Engine>(e);
      const RecordingEngine recorder(*engine);
      const GraspSimulator sim = make_sim(recorder, s, object, false);
      sim.nominal_record();
      body(name, e, *engine, recorder, sim, s);
    }
  }
}

// What getting a grasp's world costs against the grasp (issue 18 item 3): per engine, the worlds
// of the cube's and the bracket's nominal grasp (recorded) built again 20 times each — compiled,
// made and reset, as every grasp did before — against a kept world of the same model reset to
// the same poses, as a grasp does now; and the grasp itself.
int bench_build(int repeats) {
  std::printf("%-10s %-7s %12s %12s %12s %12s\n", "scenario", "engine", "grasp_ms", "build_ms", "reset_ms", "build/grasp");
  for_each_recorded_setup([&](const char* name, const std::string& e, const Engine& engine, const RecordingEngine& recorder,
                              const GraspSimulator& sim, const Scenario& s) {
    std::vector<double> grasp, build, reset;
    for (int i = 0; i < repeats; ++i) {
      recorder.recordings.clear();
      const auto t0 = Clock::now();
      sim.run(s.X_OT_nominal);
      grasp.push_back(ms_since(t0));
      const auto t1 = Clock::now();
      for (int k = 0; k < 20; ++k)
        for (const Recording& r : recorder.recordings) built_world(engine, r);
      build.push_back(ms_since(t1) / 20);
      std::vector<std::unique_ptr<World>> kept;
      for (const Recording& r : recorder.recordings) kept.push_back(built_world(engine, r));
      const auto t2 = Clock::now();
      for (int k = 0; k < 20; ++k)
        for (std::size_t j = 0; j < kept.size(); ++j) kept[j]->reset(recorder.recordings[j].X_WB);
      reset.push_back(ms_since(t2) / 20);
    }
    std::printf("%-10s %-7s %12.2f %12.4f %12.4f %12.5f\n", name, e.c_str(), median(grasp), median(build), median(reset),
                median(build) / median(grasp));
  });
  return 0;
}

// Worlds reset grasp after grasp against a world built per grasp (issue 18 item 3), side by side
// in one process, alternating: 20 perturbed bracket grasps with IFM fingers on 2 threads per
// batch, `repeats` batches each way; the records must be the same (timings aside).
int bench_reuse(int repeats) {
  std::printf("%-10s %-7s %14s %14s %8s %10s %12s\n", "scenario", "engine", "fresh_ms", "reused_ms", "ratio", "records", "worlds_made");
  Scenario s = load_scenario(scenario_file("bracket"));
  const TriMesh object = load_solid(s.object.mesh, "object");
  s.quality.evaluation.grasps = 20;
  std::vector<Pose> grasps;
  for (const auto& g : perturbed_grasps(s.X_OT_nominal, s.quality.evaluation, s.seed)) grasps.push_back(g.X_OT);
  auto without_timing = [](std::vector<GraspRecord> rs) {
    std::string out;
    for (GraspRecord& r : rs) {
      r.wall_ms = 0;
      out += record_to_json_line(r);
    }
    return out;
  };
  for (const std::string& e : bench_engines()) {
    const auto engine = Registry::global().create<Engine>(e);
    const FingerPair fingers = generate_fingers(load_finger_method(Registry::global(), s, "ifm"), s, object, {}).pair;
    const auto model = std::make_shared<const GraspModel>(compile_model(s, fingers, &object));
    const GraspSimulator fresh(*engine, model, {}, WorldReuse::FreshPerGrasp), reused(*engine, model, {}, WorldReuse::Pooled);
    fresh.nominal_record();
    reused.nominal_record();
    std::vector<double> t_fresh, t_reused;
    bool same = true;
    for (int i = 0; i < repeats; ++i) {
      auto t0 = Clock::now();
      const std::string a = without_timing(fresh.run_batch(grasps, 2));
      t_fresh.push_back(ms_since(t0));
      t0 = Clock::now();
      const std::string b = without_timing(reused.run_batch(grasps, 2));
      t_reused.push_back(ms_since(t0));
      same = same && a == b;
    }
    std::printf("%-10s %-7s %14.1f %14.1f %8.3f %10s %5zu / %-5zu\n", "bracket", e.c_str(), median(t_fresh), median(t_reused),
                median(t_reused) / median(t_fresh), same ? "same" : "DIFFER", reused.grasp_worlds_made(), fresh.grasp_worlds_made());
  }
  return 0;
}

int bench_overhead(int repeats) {
  std::printf("%-10s %-6s %12s %12s %8s %10s\n", "scenario", "engine", "protocol_ms", "replay_ms", "ratio", "steps");
  for_each_recorded_setup([&](const char* name, const std::string& e, const Engine& engine, const RecordingEngine& recorder,
                              const GraspSimulator& sim, const Scenario& s) {
    std::vector<double> proto, raw;
    long steps = 0;
    for (int i = 0; i < repeats; ++i) {
      recorder.recordings.clear();
      const auto t0 = Clock::now();
      const GraspRecord r = sim.run(s.X_OT_nominal);
      proto.push_back(ms_since(t0));
      steps = r.steps;
      raw.push_back(replay_ms(engine, recorder.recordings));
    }
    std::printf("%-10s %-6s %12.1f %12.1f %8.3f %10ld\n", name, e.c_str(), median(proto), median(raw),
                median(proto) / median(raw), steps);
  });
  return 0;
}

// Wall time and steps summed by protocol phase over a row's grasps (GraspRecord::phase_cost).
struct PhaseTotals {
  std::array<PhaseCost, kGraspPhases> sum{};
  int grasps = 0;
  void add(const std::array<PhaseCost, kGraspPhases>& grasp) {
    for (int k = 0; k < kGraspPhases; ++k) {
      sum[k].wall_ms += grasp[k].wall_ms;
      sum[k].steps += grasp[k].steps;
    }
    ++grasps;
  }
  // place in ms per grasp (it has no steps), the stepped phases in µs per step and steps per grasp
  void print(const char* label) const {
    std::printf("%-34s %8.2f", label, sum[0].wall_ms / grasps);
    for (int k = 1; k < kGraspPhases; ++k)
      std::printf(" %7.1f (%4ld)", sum[k].steps ? 1e3 * sum[k].wall_ms / static_cast<double>(sum[k].steps) : 0.0,
                  sum[k].steps / grasps);
    std::printf("\n");
  }
};

// The bare row's phase timers in the framework's form (bare_ode.cpp uses no fingerforge type).
std::array<PhaseCost, kGraspPhases> phase_costs(const bench::BareGrasp& b) {
  static_assert(std::size(bench::BareGrasp{}.phase_ms) == kGraspPhases, "the bare row times the framework's phases");
  std::array<PhaseCost, kGraspPhases> c{};
  for (int k = 0; k < kGraspPhases; ++k) c[k] = {b.phase_steps[k], b.phase_ms[k]};
  return c;
}

// Side by side in one process, alternating so that a load change hits both: n grasps of the
// protocol on bare ODE (bare_ode.cpp) and n perturbed bracket grasps with IFM fingers on the
// ode plugin, one thread. Target (issue 16): framework / bare ≤ 1.5.
int bench_bare(int n) {
  Scenario s = load_scenario(scenario_file("bracket"));
  const TriMesh object = load_solid(s.object.mesh, "object");
  s.quality.evaluation.grasps = n;
  const auto engine = Registry::global().create<Engine>("ode");
  const GraspSimulator sim = make_sim(*engine, s, object, true);
  sim.nominal_record();
  // the same with ODE's contacts found afresh at every step instead of carried with the bodies
  // between refreshes (contact_tracking_mm, docs/engines.md): the cost of that approximation
  const GraspSimulator every_step = make_sim(*engine, s, object, true, {{"contact_tracking_mm", "0"}});
  every_step.nominal_record();
  // the solver's share: the same with the bare row's problem size — 4 manifold points per pair
  // (ODE's box–box gives the box pinch 4) and one solve per step (no Coulomb re-solve): what the
  // contact model's fidelity costs (the physics tests and cross-engine figures use 8 points per
  // pair and up to 4 solves per step)
  Scenario small = s;
  small.contact.points_per_pair = 4;
  const GraspSimulator small_lcp = make_sim(*engine, small, object, true, {{"coulomb_solves", "1"}});
  small_lcp.nominal_record();
  // ODE's friction per patch (friction_patch_deg, off by default: docs/engines.md): a smaller LCP
  // for the same points, at the price of a soft finger's limit surface in place of the points'
  const std::map<std::string, std::string> patches{{"friction_patch_deg", "15"}};
  const GraspSimulator per_patch = make_sim(*engine, s, object, true, patches);
  per_patch.nominal_record();
  // without ODE's guess of the friction from last step's (guess_friction, on by default:
  // docs/engines.md): the same problem solved from the bounds alone, what the guess saves
  const std::map<std::string, std::string> unguessed{{"guess_friction", "0"}};
  const GraspSimulator no_guess = make_sim(*engine, s, object, true, unguessed);
  no_guess.nominal_record();
  // without ODE's pressed guess (guess_pressed, on by default: docs/engines.md): the friction
  // guessed, every normal row bounded; what taking pressed points' rows without bounds saves
  const std::map<std::string, std::string> unpressed{{"guess_pressed", "0"}};
  const GraspSimulator no_pressed = make_sim(*engine, s, object, true, unpressed);
  no_pressed.nominal_record();
  // without ODE's guess of Coulomb's further passes (guess_passes, on by default: docs/engines.md):
  // a step solved again for Coulomb's law with every friction axis bounded
  const std::map<std::string, std::string> passes_bounded{{"guess_passes", "0"}};
  const GraspSimulator no_pass_guess = make_sim(*engine, s, object, true, passes_bounded);
  no_pass_guess.nominal_record();
  // without ODE's sleep (sleep_steps 0; on by default: docs/engines.md): every body solved at
  // every step, also the part resting in its fixture during the approach and a hand holding
  // still after the lift
  const std::map<std::string, std::string> awake{{"sleep_steps", "0"}};
  const GraspSimulator no_sleep = make_sim(*engine, s, object, true, awake);
  no_sleep.nominal_record();
  // The bare row's own problem in the framework: the cube scenario made the box pinch of
  // bare_ode.cpp — a 30 mm cube of 50 g on a plate, two 10 × 10 × 50 mm block fingers, their
  // tips at the cube's mid-height, each touching after 7.5 mm of travel (open gap 45 mm) — and
  // its nominal grasp, as the bare row runs one grasp. What the framework costs on the bare
  // row's problem, with its default manifold (8 points per pair) and with ODE's box–box size
  // (4), set against what the bracket IFM grasp's harder contact problem costs.
  Scenario pinch = load_scenario(scenario_file("cube"));
  pinch.fingers.left = pinch.fingers.right = FingerShape{FingerShape::Kind::Block, 0.01, 0.01, 0.05};
  pinch.gripper.stroke_m = 0.045;
  pinch.X_OT_nominal.translation().z() = 0.015 + pinch.fingers.tcp_depth_m;
  const TriMesh cube = load_solid(pinch.object.mesh, "object");
  Scenario pinch4 = pinch;
  pinch4.contact.points_per_pair = 4;
  struct PinchRow {
    const char* label;
    GraspSimulator sim;
    std::vector<double> wall = {};
    GraspRecord last = {};
  };
  PinchRow pinch_rows[] = {{"fingerforge ode, same box pinch", make_sim(*engine, pinch, cube, false)},
                           {"  4 points per pair", make_sim(*engine, pinch4, cube, false)},
                           {"  friction per patch", make_sim(*engine, pinch, cube, false, patches)},
                           {"  without the friction guess", make_sim(*engine, pinch, cube, false, unguessed)},
                           {"  without the pressed guess", make_sim(*engine, pinch, cube, false, unpressed)},
                           {"  without sleep", make_sim(*engine, pinch, cube, false, awake)}};
  for (const PinchRow& row : pinch_rows) row.sim.nominal_record();
  const auto grasps = perturbed_grasps(s.X_OT_nominal, s.quality.evaluation, s.seed);
  // the rows run beside the default one, each against its outcomes
  struct Variant {
    const char* label;
    const GraspSimulator* sim;
    std::vector<double> wall = {};
    long steps = 0;
    int same_outcome = 0;
  };
  Variant variants[] = {{"  contacts found every step", &every_step},
                        {"  4 points per pair, one solve", &small_lcp},
                        {"  friction per patch", &per_patch},
                        {"  without the friction guess", &no_guess},
                        {"  without the pressed guess", &no_pressed},
                        {"  without sleep", &no_sleep},
                        {"  without the passes' guess", &no_pass_guess}};
  std::vector<double> bare, bare_sleep, framework;
  long bare_steps = 0, framework_steps = 0;
  double lifted = 0;
  PhaseTotals bare_phases, pinch_phases, framework_phases;
  for (int i = 0; i < n; ++i) {
    const bench::BareGrasp b = bench::bare_ode_box_pinch();
    bare.push_back(b.wall_ms);
    bare_sleep.push_back(bench::bare_ode_box_pinch(true).wall_ms);
    bare_steps = b.steps;
    lifted = b.object_lifted_m;
    bare_phases.add(phase_costs(b));
    for (PinchRow& row : pinch_rows) {
      row.last = row.sim.run(pinch.X_OT_nominal);
      row.wall.push_back(row.last.wall_ms);
    }
    pinch_phases.add(pinch_rows[0].last.phase_cost);
    const GraspRecord r = sim.run(grasps[i].X_OT);
    framework_phases.add(r.phase_cost);
    framework.push_back(r.wall_ms);
    framework_steps += r.steps;
    for (Variant& v : variants) {
      const GraspRecord t = v.sim->run(grasps[i].X_OT);
      v.wall.push_back(t.wall_ms);
      v.steps += t.steps;
      v.same_outcome += t.outcome == r.outcome;
    }
  }
  std::printf("%-34s %8s %10s %10s %8s\n", "row", "grasps", "median_ms", "p90_ms", "steps");
  std::printf("%-34s %8d %10.1f %10.1f %8ld   (cube lifted %.1f mm)\n", "bare ODE, box pinch", n, median(bare), p90(bare),
              bare_steps, lifted * 1e3);
  std::printf("%-34s %8d %10.1f %10.1f %8ld\n", "  with ODE's auto-disable", n, median(bare_sleep), p90(bare_sleep), bare_steps);
  for (const PinchRow& row : pinch_rows)
    std::printf("%-34s %8d %10.1f %10.1f %8ld   (%s, cube lifted %.1f mm)\n", row.label, n, median(row.wall), p90(row.wall),
                row.last.steps, to_string(row.last.outcome),
                (row.last.X_WO_final.translation().z() - pinch.object.X_WO.translation().z()) * 1e3);
  std::printf("%-34s %8d %10.1f %10.1f %8ld   (mean)\n", "fingerforge ode, bracket IFM pert.", n, median(framework),
              p90(framework), framework_steps / n);
  for (const Variant& v : variants)
    std::printf("%-34s %8d %10.1f %10.1f %8ld   (mean; same outcome as tracked: %d of %d)\n", v.label, n, median(v.wall),
                p90(v.wall), v.steps / n, v.same_outcome, n);
  std::printf("ratio (median / median): %.2f   target <= 1.5   (found every step: %.2f; 4 points, one solve: %.2f; "
              "friction per patch: %.2f; without the friction guess: %.2f; without the pressed guess: %.2f; without sleep: %.2f; "
              "without the passes' guess: %.2f)\n",
              median(framework) / median(bare), median(variants[0].wall) / median(bare), median(variants[1].wall) / median(bare),
              median(variants[2].wall) / median(bare), median(variants[3].wall) / median(bare), median(variants[4].wall) / median(bare),
              median(variants[5].wall) / median(bare), median(variants[6].wall) / median(bare));
  std::printf("against bare ODE with its auto-disable: %.2f   (without sleep against it: %.2f)\n", median(framework) / median(bare_sleep),
              median(variants[5].wall) / median(bare_sleep));
  std::printf("the bare row's problem (fingerforge box pinch / bare box pinch): %.2f   (4 points per pair: %.2f; friction per "
              "patch: %.2f; without the friction guess: %.2f; without the pressed guess: %.2f; without sleep: %.2f)\n",
              median(pinch_rows[0].wall) / median(bare), median(pinch_rows[1].wall) / median(bare),
              median(pinch_rows[2].wall) / median(bare), median(pinch_rows[3].wall) / median(bare), median(pinch_rows[4].wall) / median(bare),
              median(pinch_rows[5].wall) / median(bare));
  // where the ratio comes from: each phase's cost per step (the bare row's place is building
  // its world; the framework's is a kept world's reset and the initial-collision check)
  std::printf("\n%-34s %8s %14s %14s %14s %14s\n", "by phase: us per step (steps)", "place_ms", "approach", "close",
              "lift", "hold");
  bare_phases.print("bare ODE, box pinch");
  pinch_phases.print("fingerforge ode, same box pinch");
  framework_phases.print("fingerforge ode, bracket IFM pert.");
  return 0;
}

int bench_parallel(int n) {
  Scenario s = load_scenario(scenario_file("bracket"));
  const TriMesh object = load_solid(s.object.mesh, "object");
  s.quality.evaluation.grasps = n;
  std::vector<Pose> grasps;
  for (const auto& g : perturbed_grasps(s.X_OT_nominal, s.quality.evaluation, s.seed)) grasps.push_back(g.X_OT);
  std::printf("%-6s %8s %10s %10s %8s %10s\n", "engine", "grasps", "1T_s", "2T_s", "speedup", "identical");
  for (const std::string& e : bench_engines()) {
    const auto engine = Registry::global().create<Engine>(e);
    const GraspSimulator sim = make_sim(*engine, s, object, false);
    sim.nominal_record();
    auto t0 = Clock::now();
    const auto a = sim.run_batch(grasps, 1);
    const double t1 = ms_since(t0) / 1e3;
    t0 = Clock::now();
    const auto b = sim.run_batch(grasps, 2);
    const double t2 = ms_since(t0) / 1e3;
    bool same = true;
    for (std::size_t i = 0; i < a.size(); ++i)
      same &= a[i].outcome == b[i].outcome && a[i].steps == b[i].steps && a[i].X_TO_final.matrix() == b[i].X_TO_final.matrix();
    std::printf("%-6s %8d %10.2f %10.2f %8.2f %10s\n", e.c_str(), n, t1, t2, t1 / t2, same ? "yes" : "NO");
  }
  return 0;
}

TriMesh sphere(double r, int triangles);

// The cube scenario with spheres of growing triangle count in place of the cube.
int bench_meshsize(int repeats) {
  Scenario s = load_scenario(scenario_file("cube"));
  std::printf("%-6s %10s %12s %10s\n", "engine", "triangles", "compile_ms", "grasp_ms");
  for (const std::string& e : bench_engines()) {
    const auto engine = Registry::global().create<Engine>(e);
    for (int tris : {1000, 10000, 100000}) {
      TriMesh obj = sphere(0.015, tris);
      Pose X = Pose::Identity();
      X.translation() = Vec3(0, 0, 0.015);
      transform(obj, X);
      const auto t0 = Clock::now();
      const auto model = std::make_shared<const GraspModel>(compile_model(s, base_fingers(s), &obj));
      const double compile = ms_since(t0);
      const GraspSimulator sim(*engine, model, {});
      sim.nominal_record();
      std::vector<double> wall;
      for (int i = 0; i < repeats; ++i) wall.push_back(sim.run(s.X_OT_nominal).wall_ms);
      std::printf("%-6s %10zu %12.1f %10.1f\n", e.c_str(), obj.triangle_count(), compile, median(wall));
    }
  }
  return 0;
}

int bench_ifm(int repeats) {
  // The cube scenario's fingers and grasp with a 30 mm sphere standing in for the cube.
  Scenario s = load_scenario(scenario_file("cube"));
  const FingerMethod m = load_finger_method(Registry::global(), s, "ifm");
  std::printf("%-12s %10s %10s\n", "triangles", "median_ms", "p90_ms");
  for (int tris : {1000, 10000, 100000}) {
    TriMesh obj = sphere(0.015, tris);
    Pose X = Pose::Identity();
    X.translation() = Vec3(0, 0, 0.015);
    transform(obj, X);
    std::vector<double> wall;
    for (int i = 0; i < repeats; ++i) {
      const auto t0 = Clock::now();
      const GeneratedFingers g = generate_fingers(m, s, obj, {});
      wall.push_back(ms_since(t0));
    }
    std::printf("%-12zu %10.1f %10.1f\n", obj.triangle_count(), median(wall), p90(wall));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // a line as soon as it is measured, also into a pipe
  const std::string what = argc > 1 ? argv[1] : "all";
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
  // the rows of perturbed grasps take the count as their number of grasps (default 20)
  const int grasps = argc > 2 ? repeats : 20;
  try {
    if (what == "grasps" || what == "all") bench_grasps(repeats);
    if (what == "all") std::printf("\n");
    if (what == "ifm" || what == "all") bench_ifm(repeats);
    if (what == "all") std::printf("\n");
    if (what == "perturbed" || what == "all") bench_perturbed(grasps);
    if (what == "all") std::printf("\n");
    if (what == "overhead" || what == "all") bench_overhead(repeats);
    if (what == "all") std::printf("\n");
    if (what == "build" || what == "all") bench_build(repeats);
    if (what == "all") std::printf("\n");
    if (what == "reuse" || what == "all") bench_reuse(repeats);
    if (what == "all") std::printf("\n");
    if (what == "parallel" || what == "all") bench_parallel(200);
    if (what == "all") std::printf("\n");
    if (what == "meshsize" || what == "all") bench_meshsize(repeats);
    if (what == "all") std::printf("\n");
    if (what == "bare" || what == "all") bench_bare(grasps);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fingerforge-bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
