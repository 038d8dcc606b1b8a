// `fingerforge align SCENARIO [--fingers DIR | --method …] [--axes x,thz] [--every K] -o DIR`:
// the alignment experiment of the paper (Table 1 sweeps, Table 4, Figures 7 and 10). Each
// sweep offsets the nominal grasp along one axis of the TCP frame; every grasp is one row of
// grasps.csv; summary.json and table.md hold the rates per axis and per group; alignment.svg
// plots success, misalignment and failure rates against the offset, one panel per axis.
#include <chrono>
#include <filesystem>
#include <sstream>

#include "common.hpp"
#include "fingerforge/grasp_sets.hpp"
#include "fingerforge/mesh_io.hpp"
#include "fingerforge/sdk/number_text.hpp"
#include "fingerforge/quality.hpp"
#include "progress.hpp"
#include "report_json.hpp"
#include "session.hpp"
#include "svg_plot.hpp"
#include "align_experiment.hpp"
#include "fingerforge/alignment_readings.hpp"
#include "html_report.hpp"
#include "replays.hpp"

namespace ff::cli {
AlignmentRun alignment_experiment(Session& session, const std::string& axes_csv, int every, const std::filesystem::path& dir,
                                  const std::filesystem::path& replays_dir) {
  std::vector<SweepAxis> sweeps;
  const std::vector<std::string> wanted = comma_list(axes_csv);
  for (const std::string& a : wanted) {
    bool found = false;
    for (const SweepAxis& s : session.scenario.sweeps) found |= s.axis == a;
    if (!found) {
      std::string known;
      for (const SweepAxis& s : session.scenario.sweeps) known += " " + s.axis;
      throw InputError("--axes: the scenario has no sweep along '" + a + "'; its sweeps:" + known);
    }
  }
  for (const SweepAxis& s : session.scenario.sweeps)
    if (wanted.empty() || std::find(wanted.begin(), wanted.end(), s.axis) != wanted.end()) sweeps.push_back(s);
  if (sweeps.empty()) throw InputError(session.scenario.file.string() + ": experiments.sweeps: the scenario defines no sweeps");
  const std::vector<GraspSample> samples = every_kth_per_axis(sweep_grasps(session.scenario.X_OT_nominal, sweeps), every);
  std::vector<Pose> grasps;
  for (const GraspSample& g : samples) grasps.push_back(g.X_OT);
  Progress progress("align " + session.scenario.name, grasps.size());
  session.simulator->nominal_record();
  const auto records = session.simulator->run_batch(grasps, session.threads, [&](std::size_t d) { progress.update(d); });
  progress.finish();

  // grasps.csv, and the rates per axis, per group and in total, under each reading: strict, the
  // scenario's free axes, the public code's weights (alignment_criterion.hpp)
  const AlignmentSpec& A = session.scenario.alignment;
  const std::vector<AlignmentReading> readings = alignment_readings(A);
  const AlignmentReading criterion = alignment_criterion(A);
  const std::optional<Pose> expected = session.simulator->expected_pose();
  const auto by_reading = outcomes_by_reading(records, expected, readings);
  const std::size_t R = readings.size();
  std::ostringstream csv;
  csv << "axis,offset,unit,outcome,reason,pose_error_mm,pose_error_deg";
  for (const AlignmentReading& rd : readings) csv << ",outcome_" << rd.name;
  for (const char* a : kTcpAxes) csv << ",error_" << a << "_" << axis_unit(a);
  csv << '\n';
  struct Group {
    Rates scenario;
    std::vector<Rates> reading;
    BeyondByAxis beyond;
  };
  auto blank = [&] { return Group{{}, std::vector<Rates>(R), {}}; };
  std::map<std::string, Group> per_axis;
  Group position = blank(), angle = blank(), total = blank();
  for (std::size_t i = 0; i < records.size(); ++i) {
    const GraspRecord& r = records[i];
    std::string reason = r.outcome == Outcome::Failure ? r.reason_class() : "";
    char line[256];
    std::snprintf(line, sizeof line, "%s,%.6g,%s,%s,%s,%.6g,%.6g", samples[i].axis.c_str(), samples[i].offset,
                  axis_unit(samples[i].axis).c_str(), to_string(r.outcome), reason.c_str(), r.error_mm, r.error_deg);
    csv << line;
    for (std::size_t k = 0; k < R; ++k) csv << ',' << to_string(by_reading[k][i]);
    const bool judged = r.held() && expected;  // a pose error exists
    const std::array<double, 6> e = judged ? axis_errors(*expected, r.X_TO_final, A.p_OR) : std::array<double, 6>{};
    for (double v : e) {
      char b[32];
      std::snprintf(b, sizeof b, ",%.6g", v);
      csv << b;
    }
    csv << '\n';
    if (!per_axis.count(samples[i].axis)) per_axis[samples[i].axis] = blank();
    for (Group* g : {&per_axis[samples[i].axis], angular_axis(samples[i].axis) ? &angle : &position, &total}) {
      g->scenario.add(r.outcome);
      for (std::size_t k = 0; k < R; ++k) g->reading[k].add(by_reading[k][i]);
      if (judged) g->beyond.add(e, criterion);
    }
  }
  auto group_json = [&](const Group& g) {
    nlohmann::json j = g.scenario.json();
    for (std::size_t k = 0; k < R; ++k) j["readings"][readings[k].name] = g.reading[k].json();
    j["beyond_threshold_by_tcp_axis"] = g.beyond.json();
    return j;
  };
  nlohmann::json axes_json = nlohmann::json::object();
  for (const auto& [a, g] : per_axis) axes_json[a] = group_json(g);
  nlohmann::json readings_json = nlohmann::json::array();
  for (const AlignmentReading& rd : readings)
    readings_json.push_back({{"name", rd.name}, {"label", reading_label(rd)}, {"free", rd.free.text()}, {"w_lin_per_mm", rd.w_lin},
                             {"w_ang_per_deg", rd.w_ang}, {"epsilon", rd.epsilon}, {"inclusive", rd.inclusive}});
  nlohmann::json summary{{"scenario", session.scenario.name},
                         {"fingers", {{"method", session.model->fingers.method}, {"parameters", session.model->fingers.params}}},
                         {"engine", session.engine_name},
                         {"every", every},
                         {"grasps", records.size()},
                         {"nominal", to_string(session.simulator->nominal_record().outcome)},
                         {"alignment", {{"free", A.free.text()}, {"weights", A.weights}, {"reference", A.reference}, {"readings", readings_json}}},
                         {"per_axis", axes_json},
                         {"position_offsets", group_json(position)},
                         {"angle_offsets", group_json(angle)},
                         {"total", group_json(total)}};
  // table.md: outcome rates under each reading, then where the misalignment comes from
  std::ostringstream table;
  table << "| " << session.scenario.name << " (" << session.model->fingers.method << ", " << session.engine_name << ") | grasps";
  for (const AlignmentReading& rd : readings) table << " | " << reading_label(rd) << ": S / M %";
  table << " | failure % |\n|---|---";
  for (std::size_t k = 0; k < R; ++k) table << "|---";
  table << "|---|\n";
  auto row = [&](const std::string& name, const Group& g) {
    table << "| " << name << " | " << g.scenario.n;
    for (const Rates& r : g.reading) {
      char b[64];
      std::snprintf(b, sizeof b, " | %.1f / %.1f", r.pct(r.s), r.pct(r.m));
      table << b;
    }
    char b[64];
    std::snprintf(b, sizeof b, " | %.1f |\n", g.scenario.pct(g.scenario.f));
    table << b;
  };
  for (const auto& [a, g] : per_axis) row(a + " (" + axis_unit(a) + ")", g);
  row("position offsets", position);
  row("angle offsets", angle);
  row("total", total);
  table << "\nOutcome (S, Eq. 2 of the scenario): " << reading_label(criterion)
        << ". Held grasps whose error along or about one TCP axis alone is beyond the threshold, %:\n\n| sweep | held";
  for (const char* a : kTcpAxes) table << " | " << a;
  table << " |\n|---|---|---|---|---|---|---|---|\n";
  auto beyond_row = [&](const std::string& name, const BeyondByAxis& b) {
    table << "| " << name << " | " << b.held;
    for (int k = 0; k < 6; ++k) {
      char c[32];
      std::snprintf(c, sizeof c, " | %.1f", b.pct(k));
      table << c;
    }
    table << " |\n";
  };
  for (const auto& [a, g] : per_axis) beyond_row(a, g.beyond);
  beyond_row("total", total.beyond);

  // Figures 7/10: rates against offset, a centred moving window of ±5 samples
  std::vector<Panel> panels;
  for (const SweepAxis& sw : sweeps) {
    std::vector<std::size_t> idx;
    for (std::size_t i = 0; i < samples.size(); ++i)
      if (samples[i].axis == sw.axis) idx.push_back(i);
    Panel p{sw.axis, "offset (" + axis_unit(sw.axis) + ")", "% of grasps", 0, 100,
            {{"success", "#2a9d3f", {}, {}}, {"misaligned", "#e9a21b", {}, {}}, {"failure", "#c0392b", {}, {}}}};
    // the strict success beside the scenario's when its free axes make them differ
    if (A.free.any()) p.series.push_back({"success, strict", "#7fc99a", {}, {}});
    for (std::size_t k = 0; k < idx.size(); ++k) {
      Rates w, strict;
      for (std::size_t q = (k >= 5 ? k - 5 : 0); q <= std::min(idx.size() - 1, k + 5); ++q) {
        w.add(records[idx[q]].outcome);
        strict.add(by_reading[0][idx[q]]);
      }
      for (auto& s : p.series) s.x.push_back(samples[idx[k]].offset);
      p.series[0].y.push_back(w.pct(w.s));
      p.series[1].y.push_back(w.pct(w.m));
      p.series[2].y.push_back(w.pct(w.f));
      if (A.free.any()) p.series[3].y.push_back(strict.pct(strict.s));
    }
    panels.push_back(p);
  }
  std::filesystem::create_directories(dir);
  write_file_atomic(dir / "grasps.csv", csv.str());
  write_file_atomic(dir / "summary.json", summary.dump(2) + "\n");
  write_file_atomic(dir / "table.md", table.str());
  const std::string png = write_svg_and_png(
      (dir / "alignment.svg").string(),
      svg_plot(session.scenario.name + ": outcome rates against offset (" + session.model->fingers.method + ", " +
                   session.engine_name + ")",
               panels));
  record_replays(session, sweep_replays(samples, records), replays_dir);
  return {summary, table.str(), png};
}


Command add_align_command(CLI::App& app) {
  auto* sub = app.add_subcommand("align", "Run the offset sweeps (paper Table 1) and write grasps.csv, summary, table and plots");
  auto opt = std::make_shared<SessionOptions>();
  auto out = std::make_shared<std::string>();
  auto axes = std::make_shared<std::string>();
  auto every = std::make_shared<int>(1);
  auto json = std::make_shared<bool>(false);
  add_session_options(*sub, *opt);
  sub->add_option("--axes", *axes, "Only these sweep axes, e.g. x,thz (default: every sweep of the scenario)");
  sub->add_option("--every", *every, "Only every K-th sample of each sweep (K = 1: all)")->check(CLI::PositiveNumber);
  sub->add_option("-o,--output", *out, "Folder for grasps.csv, summary.json, table.md and alignment.svg")->required();
  sub->add_flag("--json", *json, "Print summary.json on stdout");
  return {sub, [=] {
            const auto t0 = std::chrono::steady_clock::now();
            Session session(*opt);
            const AlignmentRun run = alignment_experiment(session, *axes, *every, *out, std::filesystem::path(*out) / "replays");
            record_replays(session, {nominal_replay(session)}, std::filesystem::path(*out) / "replays");
            const std::string& png = run.png;
            const nlohmann::json& summary = run.summary;
            const std::filesystem::path dir = *out;
            const std::string table = run.table;
            if (*json) std::cout << summary.dump(2) << '\n';
            else std::cout << table << "written: " << dir.string() << "/{grasps.csv,summary.json,table.md,alignment.svg"
                           << (png.empty() ? "" : ",alignment.png") << ",replays/}\n";
            write_report_sources(dir, "align", *opt, session,
                                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
            finish_report(dir, *json);
            return kExitOk;
          }};
}

}  // namespace ff::cli
