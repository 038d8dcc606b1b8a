// `fingerforge simulate SCENARIO`: one grasp (the nominal one, or offset from it) with the
// scenario's base fingers; prints the grasp record, optionally records the trajectory.
#include <chrono>
#include <fstream>
#include <map>
#include <sstream>

#include "common.hpp"
#include "fingerforge/sdk/error.hpp"
#include "fingerforge/grasp_sets.hpp"
#include "fingerforge/mesh_io.hpp"
#include "fingerforge/registry.hpp"
#include "fingerforge/units.hpp"
#include "replays.hpp"
#include "session.hpp"

namespace ff::cli {

using namespace units;

namespace {

// N perturbed grasps as one batch: outcome counts and, with --json, every record.
int run_perturbed(Session& session, int n, bool json) {
  PerturbationSpec spec = session.scenario.quality.evaluation;
  spec.grasps = n;
  std::vector<Pose> grasps;
  for (const auto& g : perturbed_grasps(session.scenario.X_OT_nominal, spec, session.seed)) grasps.push_back(g.X_OT);
  const auto t0 = std::chrono::steady_clock::now();
  const auto records = session.simulator->run_batch(grasps, session.threads);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::map<std::string, int> counts;
  nlohmann::json list = nlohmann::json::array();
  for (const auto& r : records) {
    ++counts[r.outcome == Outcome::Failure ? "failure: " + r.reason_class() : to_string(r.outcome)];
    nlohmann::json j = record_json(r, session);
    j.erase("wall_ms");  // the only field that differs between identical runs
    list.push_back(j);
  }
  if (json) {
    std::cout << nlohmann::json{{"grasps", n}, {"seed", session.seed}, {"engine", session.engine_name}, {"counts", counts},
                                {"wall_s", wall_s}, {"records", list}}
                     .dump(2)
              << '\n';
    return kExitOk;
  }
  std::printf("%d perturbed grasps (seed %llu, engine %s) in %.2f s:\n", n, static_cast<unsigned long long>(session.seed),
              session.engine_name.c_str(), wall_s);
  for (const auto& [k, c] : counts) std::printf("  %-28s %5d  %5.1f %%\n", k.c_str(), c, 100.0 * c / n);
  return kExitOk;
}

}  // namespace

Command add_simulate_command(CLI::App& app) {
  auto* sub = app.add_subcommand("simulate", "Simulate one grasp (nominal, or --offset from it) and print its record");
  auto opt = std::make_shared<SessionOptions>();
  opt->base_by_default = true;  // simulate tests the scenario as given unless --method or --fingers
  auto offset = std::make_shared<std::string>();
  auto record = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto perturb = std::make_shared<int>(0);
  add_session_options(*sub, *opt);
  sub->add_option("--perturb", *perturb,
                  "Instead of one grasp, run N grasps perturbed as the scenario's evaluation set (seeded), in parallel")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--offset", *offset, "Offset from the nominal grasp in the TCP frame, e.g. x=1.5,thz=10 (mm, deg)");
  sub->add_option("--record", *record, "Write the trajectory (every 10 steps: poses, contacts, forces) as JSON to this file (docs/report.md)");
  sub->add_flag("--json", *json, "Print one JSON object on stdout");
  return {sub, [=] {
            Session session(*opt);
            if (*perturb > 0) return run_perturbed(session, *perturb, *json);
            const Pose X_OT = session.model->scenario.X_OT_nominal * parse_offset(*offset);
            GraspRecord rec;
            if (!record->empty()) {
              const ReplayRequest req{"simulate", offset->empty() ? "nominal grasp" : "grasp offset " + *offset,
                                      {{"kind", offset->empty() ? "nominal" : "offset"}, {"offset", *offset}}, X_OT};
              write_file_atomic(*record, record_trajectory(session, req, &rec).dump() + "\n");
            } else {
              rec = session.simulator->run(X_OT);
            }
            const nlohmann::json out = record_json(rec, session);
            if (*json) std::cout << out.dump(2) << '\n';
            else print_record(rec);
            return kExitOk;
          }};
}

}  // namespace ff::cli
