// `fingerforge evaluate SCENARIO [--method pfo|ifm] [--param k=v ...] [--engine NAME] [-o DIR]`:
// simulates the evaluation (and robustness) sets of one design and prints S C R A W T V and Q;
// writes evaluation.json (indices, weights, counts, seed, engine, timings).
#include <filesystem>

#include "common.hpp"
#include "fingerforge/evaluation.hpp"
#include "fingerforge/mesh_io.hpp"
#include "progress.hpp"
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
            Session session(*opt);
            if (*grasps > 0) session.scenario.quality.evaluation.grasps = *grasps;
            const EvaluationSets sets = evaluation_sets(session.scenario, session.seed);
            Progress progress("evaluate " + session.scenario.name, sets.evaluation.size() + sets.robustness.size());
            const Evaluation e = evaluate_design(*session.simulator, sets, session.threads,
                                                 [&](std::size_t d, std::size_t) { progress.update(d); });
            progress.finish();
            nlohmann::json j = quality_json(e.quality, session.scenario);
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
              std::filesystem::create_directories(*out);
              write_file_atomic(std::filesystem::path(*out) / "evaluation.json", full.dump(2) + "\n");
            }
            if (*json) {
              std::cout << full.dump(2) << '\n';
            } else {
              std::printf("%s, %s fingers, engine %s, seed %llu: %.1f s\n", session.scenario.name.c_str(),
                          session.model->fingers.method.c_str(), session.engine_name.c_str(),
                          static_cast<unsigned long long>(session.seed), e.wall_s);
              print_quality(e.quality);
            }
            return kExitOk;
          }};
}

}  // namespace ff::cli
