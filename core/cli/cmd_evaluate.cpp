// `fingerforge evaluate SCENARIO [--method pfo|ifm] [--param k=v ...] [--engine NAME] [-o DIR]`:
// simulates the evaluation (and robustness) sets of one design and prints S C R A W T V and Q;
// writes evaluation.json (indices, weights, counts, seed, engine, timings), the replays of the
// nominal, best and worst grasps and the HTML report (docs/report.md).
#include <chrono>
#include <filesystem>

#include "common.hpp"
#include "fingerforge/evaluation.hpp"
#include "fingerforge/mesh_io.hpp"
#include "html_report.hpp"
#include "progress.hpp"
#include "replays.hpp"
#include "report_json.hpp"
#include "session.hpp"

namespace ff::cli {

Command add_evaluate_command(CLI::App& app) {
  auto* sub = app.add_subcommand("evaluate", "Simulate the evaluation sets of one design and print its quality indices");
  auto opt = std::make_shared<SessionOptions>();
  auto out = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto grasps = std::make_shared<int>(-1);
  add_session_options(*sub, *opt);
  sub->add_option("--grasps", *grasps, "Evaluation set size (default: the scenario's quality.evaluation.grasps)")
      ->check(CLI::PositiveNumber);
  sub->add_option("-o,--output", *out, "Folder to write evaluation.json into");
  sub->add_flag("--json", *json, "Print evaluation.json on stdout");
  return {sub, [=] {
            const auto t0 = std::chrono::steady_clock::now();
            Session session(*opt);
            if (*grasps > 0) session.scenario.quality.evaluation.grasps = *grasps;
            const EvaluationSets sets = evaluation_sets(session.scenario, session.seed);
            Progress progress("evaluate " + session.scenario.name, sets.evaluation.size() + sets.robustness.size());
            const Evaluation e = evaluate_design(*session.simulator, sets, session.threads,
                                                 [&](std::size_t d, std::size_t) { progress.update(d); });
            progress.finish();
            const CaptureAnalysis capture = analyze_capture(*session.model);
            nlohmann::json j = quality_json(e.quality, session.scenario);
            j["capture"] = capture_json(capture);
            j["scenario"] = session.scenario.name;
            j["fingers"] = {{"method", session.model->fingers.method}, {"parameters", session.model->fingers.params}};
            j["engine"] = session.engine_name;
            j["contact_handling"] = session.engine->contact_handling();
            j["seed"] = session.seed;
            j["nominal"] = {{"outcome", to_string(e.nominal.outcome)}, {"reason", e.nominal.reason}};
            nlohmann::json full = j;
            full["timings"] = {{"wall_s", e.wall_s},
                               {"grasps", e.evaluation.size() + e.robustness.size()},
                               {"threads", session.threads}};
            if (!out->empty()) {
              const std::filesystem::path dir = *out;
              std::filesystem::create_directories(dir);
              write_file_atomic(dir / "evaluation.json", full.dump(2) + "\n");
              std::vector<ReplayRequest> replays{nominal_replay(session)};
              for (ReplayRequest& r : evaluation_replays(sets.evaluation, e.evaluation)) replays.push_back(std::move(r));
              record_replays(session, replays, dir / "replays");
              write_report_sources(dir, "evaluate", *opt, session,
                                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
            }
            if (*json) {
              std::cout << full.dump(2) << '\n';
            } else {
              std::printf("%s, %s fingers, engine %s, seed %llu: %.1f s\n", session.scenario.name.c_str(),
                          session.model->fingers.method.c_str(), session.engine_name.c_str(),
                          static_cast<unsigned long long>(session.seed), e.wall_s);
              print_quality(e.quality);
              print_capture(capture);
            }
            if (!out->empty()) finish_report(*out, *json);
            return kExitOk;
          }};
}

}  // namespace ff::cli
