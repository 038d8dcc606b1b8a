// `fingerforge compare SCENARIO --engines ode,bullet [finger options] [--experiment
// evaluation|alignment] [--every K] -o DIR`: the identical grasp list on each engine.
// compare.json and report.md: per engine the outcome rates, time per grasp and the analytic
// physics checks; per pair of engines the share of grasps with the same outcome, the confusion
// table, and for grasps both held the difference of the final object pose (median, p95);
// compare.svg: success rate against offset per engine (alignment experiment); grasps.csv: each
// grasp's outcome per engine; the HTML report (docs/report.md).
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <sstream>

#include "common.hpp"
#include "fingerforge/alignment_readings.hpp"
#include "fingerforge/engine_comparison.hpp"
#include "fingerforge/engine_features.hpp"
#include "fingerforge/sdk/error.hpp"
#include "fingerforge/evaluation.hpp"
#include "fingerforge/mesh_io.hpp"
#include "fingerforge/sdk/number_text.hpp"
#include "fingerforge/physics_checks.hpp"
#include "progress.hpp"
#include "html_report.hpp"
#include "replays.hpp"
#include "session.hpp"
#include "svg_plot.hpp"

namespace ff::cli {

Command add_compare_command(CLI::App& app) {
  auto* sub = app.add_subcommand("compare", "Run the same grasps on several engines and compare outcomes and poses");
  auto opt = std::make_shared<SessionOptions>();
  auto engines = std::make_shared<std::string>("ode,bullet");
  auto experiment = std::make_shared<std::string>("alignment");
  auto every = std::make_shared<int>(1);
  auto out = std::make_shared<std::string>();
  add_session_options(*sub, *opt);
  sub->add_option("--engines", *engines, "Comma-separated engine plugins (default: ode,bullet)");
  sub->add_option("--experiment", *experiment, "evaluation (the perturbed set) or alignment (the sweeps)")
      ->check(CLI::IsMember({"evaluation", "alignment"}));
  sub->add_option("--every", *every, "Alignment: every K-th sample of each sweep")->check(CLI::PositiveNumber);
  sub->add_option("-o,--output", *out, "Folder for compare.json, report.md and compare.svg")->required();
  return {sub, [=] {
            const std::vector<std::string> names = comma_list(*engines);
            if (names.size() < 2) throw InputError("--engines: give at least two engines, e.g. ode,bullet");
            // each one known (else the known ones are listed) and able to run the protocol, before any runs
            for (const auto& n : names)
              require_engine_features(Registry::global().require(PluginKind::Engine, n), grasp_protocol_features(),
                                      "the grasp protocol");

            const auto t_start = std::chrono::steady_clock::now();
            SessionOptions first = *opt;
            first.engine = names[0];
            Session session(first);
            const Scenario& s = session.scenario;
            std::vector<GraspSample> samples;
            if (*experiment == "evaluation") {
              for (const auto& g : perturbed_grasps(s.X_OT_nominal, s.quality.evaluation, session.seed)) samples.push_back(g);
            } else {
              samples = every_kth_per_axis(sweep_grasps(s.X_OT_nominal, s.sweeps), *every);
            }
            if (samples.empty()) throw InputError(s.file.string() + ": no grasps for the " + *experiment + " experiment");
            std::vector<Pose> grasps;
            for (const auto& g : samples) grasps.push_back(g.X_OT);

            std::vector<EngineRun> runs;
            // every engine judged by each reading (strict, the scenario's free axes, code weights)
            // against its own nominal grasp
            const std::vector<AlignmentReading> readings = alignment_readings(s.alignment);
            for (const std::string& name : names) {
              // Settings belong to the engine that the scenario configures; others run with defaults.
              const auto settings = name == engine_name_of(s) ? session.engine_settings : std::map<std::string, std::string>{};
              Progress progress("compare " + s.name + " on " + name, grasps.size());
              runs.push_back(run_on_engine(name, session.model, settings, grasps, session.threads, readings,
                                           [&](std::size_t d) { progress.update(d); }));
              progress.finish();
            }

            nlohmann::json j{{"scenario", s.name},
                             {"experiment", *experiment},
                             {"every", *every},
                             {"grasps", grasps.size()},
                             {"fingers", {{"method", session.model->fingers.method}, {"parameters", session.model->fingers.params}}}};
            std::ostringstream md;
            md << "# " << s.name << ": " << grasps.size() << " grasps (" << *experiment << ") on " << *engines << "\n\n";
            md << "| engine | narrow phase | success % | misaligned % | failure % | ms per grasp (wall, "
               << (session.threads ? std::to_string(session.threads) + " threads" : std::string("all cores"))
               << ") |\n|---|---|---|---|---|---|\n";
            nlohmann::json per_engine = nlohmann::json::object();
            for (const EngineRun& r : runs) {
              const OutcomeCounts c = count_outcomes(r.records);
              nlohmann::json checks = nlohmann::json::array();
              for (const PhysicsCheck& pc : r.checks)
                checks.push_back({{"name", pc.name}, {"measured", pc.measured}, {"expected", pc.expected},
                                  {"tolerance", pc.tolerance}, {"unit", pc.unit}, {"pass", pc.pass()}});
              per_engine[r.name] = {{"contact_handling", r.contact_handling},
                                    {"success_pct", 100.0 * c.success / c.total},
                                    {"misaligned_pct", 100.0 * c.misaligned / c.total},
                                    {"failure_pct", 100.0 * c.failure / c.total},
                                    {"by_reason", c.by_reason},
                                    {"ms_per_grasp", 1e3 * r.wall_s / static_cast<double>(grasps.size())},
                                    {"physics_checks", checks}};
              for (std::size_t k = 0; k < readings.size(); ++k) per_engine[r.name]["readings"][readings[k].name] = r.reading_rates[k].json();
              char row[300];
              std::snprintf(row, sizeof row, "| %s | %s | %.1f | %.1f | %.1f | %.1f |\n", r.name.c_str(), r.contact_handling.c_str(),
                            100.0 * c.success / c.total, 100.0 * c.misaligned / c.total, 100.0 * c.failure / c.total,
                            1e3 * r.wall_s / static_cast<double>(grasps.size()));
              md << row;
            }
            md << "\nOutcome: " << reading_label(alignment_criterion(s.alignment)) << ". Success % under each alignment reading:\n\n| engine";
            for (const AlignmentReading& rd : readings) md << " | " << reading_label(rd);
            md << " |\n|---";
            for (std::size_t k = 0; k < readings.size(); ++k) md << "|---";
            md << "|\n";
            for (const EngineRun& r : runs) {
              md << "| " << r.name;
              for (const Rates& rt : r.reading_rates) {
                char b[32];
                std::snprintf(b, sizeof b, " | %.1f", rt.pct(rt.s));
                md << b;
              }
              md << " |\n";
            }
            md << "\n";
            j["engines"] = per_engine;
            md << "\n## Analytic checks\n\n| engine | check | measured | expected | tolerance | |\n|---|---|---|---|---|---|\n";
            for (const EngineRun& r : runs)
              for (const PhysicsCheck& pc : r.checks) {
                char row[300];
                std::snprintf(row, sizeof row, "| %s | %s | %.4g %s | %.4g | ±%.3g | %s |\n", r.name.c_str(), pc.name.c_str(),
                              pc.measured, pc.unit.c_str(), pc.expected, pc.tolerance, pc.pass() ? "pass" : "FAIL");
                md << row;
              }
            md << "\n## Pairs\n";
            nlohmann::json pairs = nlohmann::json::array();
            for (std::size_t a = 0; a < runs.size(); ++a)
              for (std::size_t b = a + 1; b < runs.size(); ++b) {
                const EnginePair pair = compare_pair(runs[a], runs[b]);
                const auto& confusion = pair.confusion;
                const std::vector<double>&dmm = pair.pose_difference_mm, &ddeg = pair.pose_difference_deg;
                nlohmann::json conf = nlohmann::json::object();
                for (std::size_t x = 0; x < 3; ++x)
                  for (std::size_t y = 0; y < 3; ++y) conf[kOutcomeNames[x]][kOutcomeNames[y]] = confusion[x][y];
                const double same_pct = pair.same_pct();
                nlohmann::json same_by_reading = nlohmann::json::object();
                std::string same_text;
                for (std::size_t k = 0; k < readings.size(); ++k) {
                  const double pct = pair.same_pct_by_reading[k];
                  same_by_reading[readings[k].name] = pct;
                  char t[160];
                  std::snprintf(t, sizeof t, "%s%s %.1f %%", same_text.empty() ? "" : ", ", reading_label(readings[k]).c_str(), pct);
                  same_text += t;
                }
                pairs.push_back({{"engines", {runs[a].name, runs[b].name}},
                                 {"same_outcome_pct", same_pct},
                                 {"same_outcome_pct_by_reading", same_by_reading},
                                 {"confusion", conf},
                                 {"both_held", dmm.size()},
                                 {"pose_difference_mm", {{"median", quantile(dmm, 0.5)}, {"p95", quantile(dmm, 0.95)}}},
                                 {"pose_difference_deg", {{"median", quantile(ddeg, 0.5)}, {"p95", quantile(ddeg, 0.95)}}}});
                char head[300];
                std::snprintf(head, sizeof head,
                              "\n### %s vs %s\nSame outcome: %.1f %% of grasps. Both held: %zu grasps; final object pose "
                              "difference median %.3f mm / %.3f°, 95th percentile %.3f mm / %.3f°.\n\n"
                              "| %s \\\\ %s | success | misaligned | failure |\n|---|---|---|---|\n",
                              runs[a].name.c_str(), runs[b].name.c_str(), same_pct, dmm.size(), quantile(dmm, 0.5),
                              quantile(ddeg, 0.5), quantile(dmm, 0.95), quantile(ddeg, 0.95), runs[a].name.c_str(),
                              runs[b].name.c_str());
                md << head;
                for (std::size_t x = 0; x < 3; ++x)
                  md << "| " << kOutcomeNames[x] << " | " << confusion[x][0] << " | " << confusion[x][1] << " | " << confusion[x][2] << " |\n";
                md << "\nSame outcome under each alignment reading: " << same_text << ".\n";
              }
            j["pairs"] = pairs;
            const std::filesystem::path dir = *out;
            std::filesystem::create_directories(dir);
            if (*experiment == "alignment") {
              std::vector<Panel> panels;
              const char* colours[] = {"#1f4e9c", "#c0392b", "#2a9d3f", "#8e44ad"};
              for (const SweepAxis& sw : s.sweeps) {
                Panel p{sw.axis, sw.angular() ? "offset (deg)" : "offset (mm)", "success %", 0, 100, {}};
                for (std::size_t e = 0; e < runs.size(); ++e) {
                  Series ser{runs[e].name, colours[e % 4], {}, {}};
                  std::vector<Outcome> along;
                  for (std::size_t i = 0; i < samples.size(); ++i)
                    if (samples[i].axis == sw.axis) {
                      ser.x.push_back(samples[i].offset);
                      along.push_back(runs[e].records[i].outcome);
                    }
                  ser.y = windowed_success_pct(along, 5);
                  p.series.push_back(ser);
                }
                panels.push_back(p);
              }
              write_svg_and_png((dir / "compare.svg").string(), svg_plot(s.name + ": success rate against offset, per engine", panels));
            }
            // grasps.csv: every grasp's outcome per engine (the report plots it against the offset)
            std::ostringstream csv;
            csv << "axis,offset,unit";
            for (const EngineRun& r : runs) csv << ',' << r.name;
            csv << '\n';
            for (std::size_t i = 0; i < samples.size(); ++i) {
              char head[120];
              const bool evaluation = samples[i].axis.empty();
              std::snprintf(head, sizeof head, "%s,%.6g,%s", evaluation ? "evaluation" : samples[i].axis.c_str(),
                            evaluation ? static_cast<double>(i + 1) : samples[i].offset,
                            evaluation ? "grasp" : axis_unit(samples[i].axis).c_str());
              csv << head;
              for (const EngineRun& r : runs) csv << ',' << to_string(r.records[i].outcome);
              csv << '\n';
            }
            write_file_atomic(dir / "grasps.csv", csv.str());
            write_file_atomic(dir / "compare.json", j.dump(2) + "\n");
            write_file_atomic(dir / "report.md", md.str());
            std::cout << md.str();
            // the report: the nominal grasp replayed on the first engine
            record_replays(session, {nominal_replay(session)}, dir / "replays");
            write_report_sources(dir, "compare", first, session,
                                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count());
            finish_report(dir, false);
            return kExitOk;
          }};
}

}  // namespace ff::cli
