// `fingerforge design SCENARIO --method pfo|ifm [--engine NAME] [--optimizer NAME]
// [--algorithm NAME] [--budget N] [--grasps N] -o DIR` and `fingerforge design --resume DIR`:
// the whole method. Optimizes the finger parameters for Q, journaling every evaluation, then
// writes the best fingers (left.stl, right.stl, fingers.json), design.json, journal.jsonl,
// convergence.svg and, unless --no-align, the alignment experiment of the best design; then
// replays of a few grasps and the HTML report (docs/report.md).
#include <filesystem>
#include <fstream>

#include "align_experiment.hpp"
#include "common.hpp"
#include "fingerforge/design.hpp"
#include "fingerforge/sdk/error.hpp"
#include "fingerforge/mesh_io.hpp"
#include "fingers_json.hpp"
#include "html_report.hpp"
#include "replays.hpp"
#include "report_json.hpp"
#include "session.hpp"
#include "svg_plot.hpp"

namespace ff::cli {
namespace {

struct DesignOptions {
  SessionOptions session;
  std::string optimizer, algorithm, out, resume;
  std::string objective;           ///< over the scenario's quality.objective ("" keeps it)
  double initial_step = 0;         ///< over the scenario's optimizer.initial_step (0 keeps it)
  std::vector<std::string> fixed;  ///< parameters held at their start values
  int budget = -1, grasps = -1, align_every = 1;
  double max_time_s = 0;
  bool no_align = false;
};

// run.json: the options of a run, so that --resume DIR continues it exactly.
nlohmann::json options_json(const DesignOptions& o) {
  return {{"scenario", std::filesystem::absolute(o.session.scenario).string()},
          {"method", o.session.method},
          {"params", o.session.params},
          {"engine", o.session.engine},
          {"engine_set", o.session.engine_set},
          {"alignment_weights", o.session.alignment_weights},
          {"seed", o.session.seed},
          {"optimizer", o.optimizer},
          {"algorithm", o.algorithm},
          {"budget", o.budget},
          {"grasps", o.grasps},
          {"max_time_s", o.max_time_s},
          {"align_every", o.align_every},
          {"no_align", o.no_align},
          {"objective", o.objective},
          {"initial_step", o.initial_step},
          {"fix", o.fixed}};
}

DesignOptions options_from(const nlohmann::json& j, const DesignOptions& cli) {
  DesignOptions o;
  o.session.scenario = j.at("scenario").get<std::string>();
  o.session.method = j.at("method").get<std::string>();
  o.session.params = j.at("params").get<std::vector<std::string>>();
  o.session.engine = j.at("engine").get<std::string>();
  o.session.engine_set = j.at("engine_set").get<std::vector<std::string>>();
  o.session.alignment_weights = j.value("alignment_weights", std::string());  // absent in runs before it existed
  o.session.seed = j.at("seed").get<long>();
  o.session.threads = cli.session.threads;  // the only option a resume may change: results do not depend on it
  o.optimizer = j.at("optimizer").get<std::string>();
  o.algorithm = j.at("algorithm").get<std::string>();
  o.budget = j.at("budget").get<int>();
  o.grasps = j.at("grasps").get<int>();
  o.max_time_s = j.at("max_time_s").get<double>();
  o.align_every = j.at("align_every").get<int>();
  o.no_align = j.at("no_align").get<bool>();
  o.objective = j.value("objective", std::string());  // absent in runs before it existed
  o.initial_step = j.value("initial_step", 0.0);
  o.fixed = j.value("fix", std::vector<std::string>());
  o.out = cli.resume;
  return o;
}

std::string convergence_svg(const std::vector<JournalEntry>& journal, const std::string& title, const std::string& objective) {
  // the score the search followed: Q, or the aligned-led score
  const std::string what = objective == "paper" ? "Q" : "score (" + objective + ")";
  Panel p{what + " per evaluation", "evaluation", what, 0, 1, {{what + " of the design", "#8aa0c8", {}, {}}, {"best so far", "#1f4e9c", {}, {}}}};
  double best = 0, ymax = 0.1;
  for (const JournalEntry& e : journal) {
    best = std::max(best, e.score);
    ymax = std::max(ymax, e.score);
    for (auto& s : p.series) s.x.push_back(e.k);
    p.series[0].y.push_back(e.score);
    p.series[1].y.push_back(best);
  }
  p.y_max = std::min(1.0, std::ceil(ymax * 11) / 10);
  return svg_plot(title, {p}, 1);
}

// --fix NAME: the parameter is held at its start value (e.g. a base size, for the paper's fingers).
std::vector<ParamSpec> fix_parameters(std::vector<ParamSpec> specs, const std::vector<std::string>& names) {
  for (const std::string& n : names) {
    auto it = std::find_if(specs.begin(), specs.end(), [&](const ParamSpec& p) { return p.name == n; });
    if (it == specs.end()) throw InputError("--fix " + n + ": not a parameter of this method; known: " + parameter_names(specs));
    it->fixed = true;
  }
  return specs;
}

int run(DesignOptions o) {
  const bool resume = !o.resume.empty();
  if (resume) {
    const std::filesystem::path run_file = std::filesystem::path(o.resume) / "run.json";
    if (!std::filesystem::exists(run_file)) throw InputError(run_file.string() + ": not found; --resume needs a folder a design run wrote");
    o = options_from(nlohmann::json::parse(read_file(run_file)), o);
  } else if (o.session.scenario.empty() || o.out.empty()) {
    throw InputError("design needs SCENARIO and -o DIR (or --resume DIR)");
  }
  const std::filesystem::path dir = o.out;
  Session session(o.session);
  Scenario& s = session.scenario;
  if (o.grasps > 0) s.quality.evaluation.grasps = o.grasps;
  if (!o.objective.empty()) s.quality.objective = o.objective;
  if (!session.choice.method) throw InputError("design needs a finger method (--method pfo|ifm), not fixed fingers");
  const FingerMethod& method = *session.choice.method;
  const std::string optimizer_name = o.optimizer.empty() ? s.optimizer.name : o.optimizer;
  DesignSettings settings;
  settings.algorithm = o.algorithm.empty() ? s.optimizer.algorithm : o.algorithm;
  settings.budget = o.budget > 0 ? o.budget : s.optimizer.budget;
  settings.max_time_s = o.max_time_s > 0 ? o.max_time_s : s.optimizer.wall_time_s;
  settings.x_tolerance = s.optimizer.tolerance;
  settings.initial_step = o.initial_step > 0 ? o.initial_step : s.optimizer.initial_step;
  settings.seed = session.seed;
  settings.threads = session.threads;
  const auto optimizer = Registry::global().create<Optimizer>(optimizer_name);
  {
    const auto algs = optimizer->algorithms();
    const std::vector<std::string> phases = strategy_phases(settings.algorithm);
    for (const std::string& phase : phases)
      if (phases.size() > 2 || std::find(algs.begin(), algs.end(), phase) == algs.end()) {
        std::string known;
        for (const auto& a : algs) known += " " + a;
        throw InputError("--algorithm '" + settings.algorithm + "': the " + optimizer_name + " optimizer offers:" + known +
                         " (or two of them joined by '+', e.g. direct-l+nelder-mead)");
      }
  }
  std::filesystem::create_directories(dir);
  if (!resume) write_file_atomic(dir / "run.json", options_json(o).dump(2) + "\n");
  Journal journal(dir / "journal.jsonl", resume);
  const DesignSpace space(fix_parameters(method.params, o.fixed));
  const EvaluationSets sets = evaluation_sets(s, session.seed);
  const DesignEvaluator evaluate =
      make_evaluator(s, session.object, method, *session.engine, session.engine_settings, sets, session.threads);
  log("design " + s.name + ": " + method.plugin + ", " + std::to_string(space.free.size()) + " free parameters, " +
      optimizer_name + " " + settings.algorithm + ", budget " + std::to_string(settings.budget) + " evaluations of " +
      std::to_string(sets.evaluation.size() + sets.robustness.size()) + " grasps, engine " + session.engine_name +
      (resume ? ", resuming from " + std::to_string(journal.entries().size()) + " journaled evaluations" : ""));
  const auto t0 = std::chrono::steady_clock::now();
  int fresh = 0, logged = 0;
  const DesignResult r = run_design(space, session.choice.values, *optimizer, settings, evaluate, journal,
                                    [&](const JournalEntry& e, const JournalEntry& best, bool replayed) {
                                      if (e.k + 1 <= logged && !replayed) return;  // a point proposed again
                                      logged = std::max(logged, e.k + 1);
                                      if (!replayed) ++fresh;
                                      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                                      const double eta = fresh > 0 ? el / fresh * (settings.budget - journal.entries().size()) : 0;
                                      // the score the search follows (under "paper" it is Q), then Q beside another objective's
                                      char score[100], b[300];
                                      if (s.quality.objective == "paper") std::snprintf(score, sizeof score, "Q %.4f", e.score);
                                      else std::snprintf(score, sizeof score, "%s %.4f (Q %.4f)", s.quality.objective.c_str(), e.score, e.Q);
                                      std::snprintf(b, sizeof b, "evaluation %d of %d%s: %s%s, best %.4f, ETA %.0f s", e.k + 1, settings.budget,
                                                    replayed ? " (from the journal)" : "", score, e.refused.empty() ? "" : " (refused)",
                                                    best.score, std::max(0.0, eta));
                                      log(b);
                                    });
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // The best design again, to write its fingers and its full report.
  const GeneratedFingers best = generate_fingers(method, s, session.object, r.best.params);
  const nlohmann::json fingers = write_finger_files(best, s, dir);
  session.use_fingers(best.pair);
  const Evaluation ev = evaluate_design(*session.simulator, sets, session.threads);
  const CaptureAnalysis capture = analyze_capture(*session.model);
  {
    std::vector<ReplayRequest> replays{nominal_replay(session)};
    for (ReplayRequest& q : evaluation_replays(sets.evaluation, ev.evaluation)) replays.push_back(std::move(q));
    record_replays(session, replays, dir / "replays");
  }
  nlohmann::json design{{"scenario", s.name},
                        {"method", method.plugin},
                        {"engine", session.engine_name},
                        {"engine_settings", session.engine_settings},
                        {"optimizer", optimizer_name},
                        {"algorithm", settings.algorithm},
                        {"seed", session.seed},
                        {"budget", settings.budget},
                        {"evaluations", r.evaluations},
                        {"stop_reason", r.stop_reason},
                        {"start_parameters", r.start.params},
                        {"start_indices", r.start.indices},
                        {"q_start", r.start.Q},
                        {"best_parameters", r.best.params},
                        {"best_evaluation", r.best.k},
                        {"q_best", r.best.Q},
                        {"objective", s.quality.objective},
                        {"score_start", r.start.score},
                        {"score_best", r.best.score},
                        {"quality", quality_json(ev.quality, s)},
                        {"capture", capture_json(capture)},
                        {"fingers", fingers["fingers"]}};
  write_file_atomic(dir / "convergence.svg", convergence_svg(journal.entries(), s.name + ": " + method.plugin + " " + settings.algorithm, s.quality.objective));
  if (!o.no_align) {
    const AlignmentRun a = alignment_experiment(session, "", o.align_every, dir / "alignment", dir / "replays");
    design["alignment"] = {{"every", o.align_every},
                           {"position_offsets", a.summary["position_offsets"]},
                           {"angle_offsets", a.summary["angle_offsets"]},
                           {"total", a.summary["total"]}};
  }
  nlohmann::json with_timings = design;
  with_timings["timings"] = {{"optimization_wall_s", wall_s}, {"evaluations_run_now", fresh},
                             {"evaluations_from_journal", r.replayed}, {"threads", session.threads}};
  write_file_atomic(dir / "design.json", with_timings.dump(2) + "\n");
  // The report rebuilds (and --replay re-simulates) the best fingers from their parameters.
  SessionOptions best_options = o.session;
  best_options.params.clear();
  for (const auto& [k, v] : r.best.params) {
    char term[200];
    std::snprintf(term, sizeof term, "%s=%.17g", k.c_str(), v);
    best_options.params.push_back(term);
  }
  write_report_sources(dir, "design", best_options, session,
                       std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), true);
  std::printf("%s, %s on %s: Q %.4f -> %.4f after %d evaluations (%s), %.0f s\n", s.name.c_str(), method.plugin.c_str(),
              session.engine_name.c_str(), r.start.Q, r.best.Q, r.evaluations, r.stop_reason.c_str(), wall_s);
  if (s.quality.objective != "paper")
    std::printf("  objective %s: %.4f -> %.4f\n", s.quality.objective.c_str(), r.start.score, r.best.score);
  for (const auto& [k, v] : r.best.params) std::printf("  %-14s %10.4g  (start %.4g)\n", k.c_str(), v, r.start.params.at(k));
  print_quality(ev.quality);
  print_capture(capture);
  std::printf("written: %s/{left.stl,right.stl,fingers.json,design.json,journal.jsonl,convergence.svg%s,replays/}\n", dir.c_str(),
              o.no_align ? "" : ",alignment/");
  finish_report(dir, false);
  return kExitOk;
}

}  // namespace

Command add_design_command(CLI::App& app) {
  auto* sub = app.add_subcommand("design", "Optimize the fingers for a scenario (resumable) and write the best design");
  auto o = std::make_shared<DesignOptions>();
  sub->add_option("SCENARIO", o->session.scenario, "Scenario YAML file (not with --resume)");
  add_finger_options(*sub, o->session);
  sub->add_option("--engine", o->session.engine, "Physics engine plugin (default: the scenario's)");
  sub->add_option("--engine-set", o->session.engine_set, "Engine setting key=value (repeatable)");
  add_alignment_weights_option(*sub, o->session);
  sub->add_option("--threads", o->session.threads, "Threads for grasp batches (default: all cores)")->check(CLI::NonNegativeNumber);
  sub->add_option("--seed", o->session.seed, "Random seed (default: the scenario's)")->check(CLI::NonNegativeNumber);
  sub->add_option("--optimizer", o->optimizer, "Optimizer plugin (default: the scenario's optimizer.name)");
  sub->add_option("--algorithm", o->algorithm, "Optimizer algorithm, e.g. nelder-mead, sbplx, bobyqa, cobyla, praxis, crs2, isres, direct-l");
  sub->add_option("--budget", o->budget, "Evaluations, the start included (default: the scenario's optimizer.budget)")->check(CLI::PositiveNumber);
  sub->add_option("--max-time", o->max_time_s, "Wall-time budget in s (makes the result depend on the machine's speed)");
  sub->add_option("--grasps", o->grasps, "Evaluation set size (default: the scenario's)")->check(CLI::PositiveNumber);
  sub->add_option("--align-every", o->align_every, "Alignment experiment of the best design on every K-th sweep sample")
      ->check(CLI::PositiveNumber);
  sub->add_flag("--no-align", o->no_align, "Skip the alignment experiment of the best design");
  sub->add_option("--objective", o->objective,
                  "What the search maximizes: paper (Q) or aligned (the aligned share first, Q breaking ties); default: the "
                  "scenario's quality.objective")
      ->check(CLI::IsMember({"paper", "aligned"}));
  sub->add_option("--initial-step", o->initial_step,
                  "First simplex / trust-region size in the unit box (default: the scenario's optimizer.initial_step, 0.1)")
      ->check(CLI::Range(0.001, 1.0));
  sub->add_option("--fix", o->fixed, "Hold this parameter at its start value (repeatable), e.g. --fix width_right");
  sub->add_option("-o,--output", o->out, "Folder for the results");
  sub->add_option("--resume", o->resume, "Continue the run in this folder (after a kill), with its own options");
  return {sub, [o] {
            if (!o->resume.empty() && (!o->session.scenario.empty() || !o->out.empty() || !o->session.method.empty()))
              throw InputError("--resume DIR continues a run with the options it was started with; give no SCENARIO, -o or --method");
            return run(*o);
          }};
}

}  // namespace ff::cli
