#include "html_report.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "fingerforge/sdk/error.hpp"
#include "fingerforge/grasp_sets.hpp"
#include "fingerforge/mesh_io.hpp"
#include "fingerforge/meshes.hpp"
#include "fingerforge/sdk/number_text.hpp"
#include "replays.hpp"
#include "svg_plot.hpp"

#ifndef FF_BUILD_ID
#define FF_BUILD_ID "unknown"
#endif

namespace ff::cli {
namespace fs = std::filesystem;

namespace {

constexpr const char* kBundle = "fingerforge-report.js";
constexpr const char* kStyle = "fingerforge-report.css";
constexpr std::size_t kMaxFrames = 240;  // per replay in the page: smooth enough, and a page of a few MB

// ---- small helpers ------------------------------------------------------------------------

std::string base64(std::string_view bytes) {
  static const char* const table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 | static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out += table[(v >> s) & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? table[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

nlohmann::json read_json(const fs::path& p) {
  try {
    return nlohmann::json::parse(read_file(p));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(p.string() + ": not valid JSON (" + e.what() + ")");
  }
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[40];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return b;
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',') out.emplace_back();
    else if (c != '\r') out.back() += c;
  }
  return out;
}

// A CSV file with a header line as one map per row (column name → text).
std::vector<std::map<std::string, std::string>> read_csv(const fs::path& p) {
  std::istringstream in(read_file(p));
  std::string line;
  if (!std::getline(in, line)) throw InputError(p.string() + ": empty; a header line expected");
  const std::vector<std::string> head = split_csv_line(line);
  std::vector<std::map<std::string, std::string>> rows;
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = split_csv_line(line);
    if (cells.size() != head.size())
      throw InputError(p.string() + ":" + std::to_string(n) + ": " + std::to_string(cells.size()) + " fields, " +
                       std::to_string(head.size()) + " expected (as the header)");
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < head.size(); ++i) row[head[i]] = cells[i];
    rows.push_back(std::move(row));
  }
  return rows;
}

double number_of(const std::map<std::string, std::string>& row, const std::string& key, const fs::path& file) {
  const auto it = row.find(key);
  const std::optional<double> v = it == row.end() ? std::nullopt : parse_number(it->second);
  if (!v) throw InputError(file.string() + ": column '" + key + "': a number expected");
  return *v;
}

// ---- what the page shows, from the run's files -------------------------------------------

// Alignment grasps of grasps.csv with the ids of the replays recorded for them.
nlohmann::json alignment_data(const fs::path& csv, const std::set<std::string>& replay_ids) {
  std::vector<std::string> order;
  std::map<std::string, nlohmann::json> axes;
  for (const auto& row : read_csv(csv)) {
    const std::string axis = row.at("axis");
    if (!axes.count(axis)) {
      order.push_back(axis);
      axes[axis] = {{"axis", axis}, {"unit", row.at("unit")}, {"samples", nlohmann::json::array()}};
    }
    nlohmann::json& samples = axes[axis]["samples"];
    const std::string id = sweep_replay_id(axis, samples.size());
    samples.push_back({{"offset", number_of(row, "offset", csv)},
                       {"outcome", row.at("outcome")},
                       {"reason", row.at("reason")},
                       {"error_mm", number_of(row, "pose_error_mm", csv)},
                       {"error_deg", number_of(row, "pose_error_deg", csv)},
                       {"replay", replay_ids.count(id) ? nlohmann::json(id) : nlohmann::json(nullptr)}});
  }
  nlohmann::json list = nlohmann::json::array();
  for (const std::string& a : order) list.push_back(axes[a]);
  return {{"axes", list},
          {"note", "success = held and within the scenario's alignment tolerance of the expected pose on every axis"}};
}

// How far the sweeps of an alignment run stayed aligned on each side of the nominal grasp, per
// axis: the last offset towards each side up to which every grasp ended in success (0 when
// the first one off the nominal did not). The report sets it beside the capture analysis's
// prediction (capture.hpp), as the capture test does.
nlohmann::json measured_reach(const nlohmann::json& alignment) {
  nlohmann::json out = nlohmann::json::object();
  for (const nlohmann::json& ax : alignment.at("axes")) {
    std::vector<std::pair<double, bool>> s;  // (offset, aligned), nearest the nominal first on each side
    for (const nlohmann::json& x : ax.at("samples")) s.emplace_back(x.at("offset").get<double>(), x.at("outcome") == "success");
    std::sort(s.begin(), s.end(), [](const auto& a, const auto& b) { return std::abs(a.first) < std::abs(b.first); });
    auto reach = [&](double sign) {
      double r = 0;
      for (const auto& [off, ok] : s) {
        if (sign * off <= 0) continue;
        if (!ok) break;
        r = sign * off;
      }
      return r;
    };
    out[ax.at("axis").get<std::string>()] = {{"reach_minus", reach(-1)}, {"reach_plus", reach(+1)}, {"unit", ax.at("unit")}};
  }
  return out;
}

// The report's first screen: held and aligned shares of the evaluation set, the capture
// analysis (predicted) and the sweeps' reach (measured), from what the run wrote.
nlohmann::json answer_data(const nlohmann::json* quality, const nlohmann::json* capture, const nlohmann::json* alignment) {
  nlohmann::json a = nlohmann::json::object();
  if (quality) {
    const nlohmann::json& c = quality->at("evaluation");
    a["grasps"] = c.at("grasps");
    // older run folders lack some of these: the page shows a dash
    for (const char* k : {"aligned_share", "held_share", "objective"}) a[k] = quality->value(k, nlohmann::json(nullptr));
  }
  if (capture) a["capture"] = *capture;
  if (alignment) a["measured"] = measured_reach(*alignment);
  return a;
}

// A replay file in the page's form: frames thinned to at most kMaxFrames (phase changes and
// the last frame kept), contacts on the object only, as [p (mm), force on the object (N),
// the other body's id].
nlohmann::json replay_data(const fs::path& file) {
  const nlohmann::json t = read_json(file);
  if (t.value("format", "") != kTrajectoryFormat || t.value("version", 0) != kTrajectoryVersion)
    throw InputError(file.string() + ": a " + kTrajectoryFormat + " file of version " + std::to_string(kTrajectoryVersion) +
                     " expected (record it again with this build)");
  const nlohmann::json& frames = t.at("frames");
  const std::size_t n = frames.size(), stride = std::max<std::size_t>(1, (n + kMaxFrames - 1) / kMaxFrames);
  nlohmann::json out = nlohmann::json::array();
  std::string phase;
  for (std::size_t i = 0; i < n; ++i) {
    const nlohmann::json& f = frames[i];
    const bool keep = i % stride == 0 || i + 1 == n || f.at("phase").get<std::string>() != phase;
    phase = f.at("phase").get<std::string>();
    if (!keep) continue;
    nlohmann::json cs = nlohmann::json::array();
    for (const nlohmann::json& c : f.at("contacts")) {
      const int a = c[0].get<int>(), b = c[1].get<int>();
      if (a != kObjectBody && b != kObjectBody) continue;
      const double s = a == kObjectBody ? 1.0 : -1.0;  // the file holds the force on body a
      cs.push_back({c[2], c[3], c[4], s * c[9].get<double>(), s * c[10].get<double>(), s * c[11].get<double>(),
                    a == kObjectBody ? b : a});
    }
    out.push_back({{"t_s", f.at("t_s")}, {"phase", phase}, {"X_WB", f.at("X_WB")}, {"contacts", cs}});
  }
  return {{"label", t.at("label")}, {"grasp", t.at("grasp")}, {"record", t.at("record")}, {"frames", out}};
}

nlohmann::json scene_data(const fs::path& dir) {
  const fs::path scene_dir = dir / "scene";
  const nlohmann::json s = read_json(scene_dir / "scene.json");
  nlohmann::json bodies = nlohmann::json::array();
  for (const nlohmann::json& b : s.at("bodies")) {
    nlohmann::json out{{"name", b.at("name")}, {"colour", b.at("colour")}, {"opacity", b.at("opacity")}, {"stl", nullptr}};
    if (!b.at("file").is_null()) out["stl"] = base64(read_file(scene_dir / b.at("file").get<std::string>()));
    bodies.push_back(out);
  }
  return {{"bodies", bodies}, {"ground_plane", s.at("ground_plane")}, {"X_WB_start", s.at("X_WB_start")}};
}

nlohmann::json quality_data(const nlohmann::json& q, const nlohmann::json* start) {
  nlohmann::json out{{"best", {{"indices", q.at("indices")}, {"Q", q.at("Q")}}},
                     {"weights", q.at("weights")},
                     {"counts", q.at("evaluation")},
                     {"warnings", q.value("warnings", nlohmann::json::array())}};
  if (start) out["start"] = *start;
  return out;
}

nlohmann::json compare_data(const fs::path& dir) {
  const nlohmann::json c = read_json(dir / "compare.json");
  nlohmann::json out{{"engines", c.at("engines")}, {"pairs", c.at("pairs")}, {"samples", nlohmann::json::array()}};
  if (fs::exists(dir / "grasps.csv"))
    for (const auto& row : read_csv(dir / "grasps.csv")) {
      nlohmann::json outcomes = nlohmann::json::object();
      for (const auto& [engine, _] : c.at("engines").items()) outcomes[engine] = row.at(engine);
      out["samples"].push_back(
          {{"axis", row.at("axis")}, {"unit", row.at("unit")}, {"offset", number_of(row, "offset", dir / "grasps.csv")}, {"outcomes", outcomes}});
    }
  return out;
}

// Replay files in the order the viewer lists them: nominal, evaluation, sweeps.
std::vector<fs::path> replay_files(const fs::path& dir) {
  std::vector<fs::path> files;
  if (fs::is_directory(dir / "replays"))
    for (const auto& e : fs::directory_iterator(dir / "replays"))
      if (e.path().extension() == ".json") files.push_back(e.path());
  auto rank = [](const fs::path& p) {
    const std::string s = p.stem().string();
    return s == "nominal" ? 0 : s.rfind("evaluation", 0) == 0 ? 1 : 2;
  };
  std::sort(files.begin(), files.end(), [&](const fs::path& a, const fs::path& b) {
    return rank(a) != rank(b) ? rank(a) < rank(b) : a.stem().string() < b.stem().string();
  });
  return files;
}

nlohmann::json report_data(const fs::path& dir) {
  if (!fs::exists(dir / "source.json"))
    throw InputError(dir.string() + ": no source.json; a folder written by design, evaluate, align or compare expected");
  const nlohmann::json src = read_json(dir / "source.json");
  if (src.value("format", "") != "fingerforge-run" || src.value("version", 0) != kReportVersion)
    throw InputError((dir / "source.json").string() + ": a fingerforge-run file of version " + std::to_string(kReportVersion) +
                     " expected");
  const std::string kind = src.at("kind").get<std::string>();
  nlohmann::json R{{"format", "fingerforge-report"}, {"version", kReportVersion}, {"kind", kind}};

  nlohmann::json replays = nlohmann::json::object(), order = nlohmann::json::array();
  std::set<std::string> ids;
  for (const fs::path& f : replay_files(dir)) {
    replays[f.stem().string()] = replay_data(f);
    order.push_back(f.stem().string());  // JSON objects have no order: the viewer lists these
    ids.insert(f.stem().string());
  }
  R["replays"] = replays;
  R["replay_order"] = order;
  R["scene"] = scene_data(dir);

  nlohmann::json facts{{"command", src.at("command_line")},
                       {"scenario file", src.at("session").at("scenario")},
                       {"engine", src.at("engine")},
                       {"seed", src.at("session").at("seed")},
                       {"fingers", src.at("fingers")},
                       {"build", src.at("build")},
                       {"written (UTC)", src.at("created_utc")},
                       {"wall time (s)", std::round(src.at("timings").at("wall_s").get<double>() * 10) / 10},
                       {"threads", src.at("timings").at("threads").get<int>() == 0 ? nlohmann::json("all cores")
                                                                                   : src.at("timings").at("threads")}};
  std::string headline;
  char b[400];
  nlohmann::json quality_raw, capture;  // for the first screen (answer_data), where the run wrote them
  if (kind == "design") {
    const nlohmann::json d = read_json(dir / "design.json");
    quality_raw = d.at("quality");
    capture = d.value("capture", nlohmann::json(nullptr));
    const nlohmann::json start{{"indices", d.at("start_indices")}, {"Q", d.at("q_start")}};
    R["quality"] = quality_data(d.at("quality"), &start);
    nlohmann::json conv = nlohmann::json::array();
    std::istringstream in(read_file(dir / "journal.jsonl"));
    for (std::string line; std::getline(in, line);)
      if (!line.empty()) {
        const nlohmann::json e = nlohmann::json::parse(line);
        conv.push_back({{"k", e.at("k")}, {"Q", e.at("Q")}, {"refused", e.at("refused")}});
      }
    R["convergence"] = conv;
    facts["optimizer"] = d.at("optimizer").get<std::string>() + " " + d.at("algorithm").get<std::string>();
    facts["evaluations"] = d.at("evaluations");
    facts["stop reason"] = d.at("stop_reason");
    facts["best parameters"] = d.at("best_parameters");
    std::snprintf(b, sizeof b, "%s fingers designed on %s: Q %.4f → %.4f after %d evaluations", d.at("method").get<std::string>().c_str(),
                  d.at("engine").get<std::string>().c_str(), d.at("q_start").get<double>(), d.at("q_best").get<double>(),
                  d.at("evaluations").get<int>());
    headline = b;
    if (fs::exists(dir / "alignment" / "grasps.csv")) R["alignment"] = alignment_data(dir / "alignment" / "grasps.csv", ids);
  } else if (kind == "evaluate") {
    const nlohmann::json e = read_json(dir / "evaluation.json");
    quality_raw = e;
    capture = e.value("capture", nlohmann::json(nullptr));
    R["quality"] = quality_data(e, nullptr);
    std::snprintf(b, sizeof b, "evaluation on %s: Q = %.4f, %d of %d grasps succeeded", e.at("engine").get<std::string>().c_str(),
                  e.at("Q").get<double>(), e.at("evaluation").at("success").get<int>(), e.at("evaluation").at("grasps").get<int>());
    headline = b;
  } else if (kind == "align") {
    R["alignment"] = alignment_data(dir / "grasps.csv", ids);
    const nlohmann::json s = read_json(dir / "summary.json");
    std::snprintf(b, sizeof b, "alignment sweeps on %s: %d grasps, %.1f %% success, %.1f %% misaligned, %.1f %% failure",
                  s.at("engine").get<std::string>().c_str(), s.at("grasps").get<int>(), s.at("total").at("success_pct").get<double>(),
                  s.at("total").at("misaligned_pct").get<double>(), s.at("total").at("failure_pct").get<double>());
    headline = b;
    // with free axes, the strict success beside it (alignment_criterion.hpp)
    const nlohmann::json& readings = s.at("total").value("readings", nlohmann::json::object());
    if (readings.contains("free")) {
      std::snprintf(b, sizeof b, " with free axes %s (strict: %.1f %% success)", s.at("alignment").at("free").get<std::string>().c_str(),
                    readings.at("strict").at("success_pct").get<double>());
      headline += b;
    }
  } else if (kind == "compare") {
    R["compare"] = compare_data(dir);
    const nlohmann::json c = read_json(dir / "compare.json");
    headline = std::to_string(c.at("grasps").get<int>()) + " grasps (" + c.at("experiment").get<std::string>() + ") on " +
               std::to_string(c.at("engines").size()) + " engines";
  } else {
    throw InputError((dir / "source.json").string() + ": kind '" + kind + "': design, evaluate, align or compare expected");
  }
  R["answer"] = answer_data(quality_raw.is_null() ? nullptr : &quality_raw, capture.is_null() ? nullptr : &capture,
                            R.contains("alignment") ? &R.at("alignment") : nullptr);
  R["summary"] = {{"scenario", src.at("scenario_name")}, {"headline", headline}, {"dir", dir.string()}, {"facts", facts}};
  return R;
}

fs::path assets_dir() {
  for (const fs::path& d : {fs::path(FF_REPORT_BUILD_DIR), fs::path(FF_REPORT_INSTALL_DIR)})
    if (fs::exists(d / kBundle) && fs::exists(d / kStyle)) return d;
  throw RuntimeError(std::string("the report's viewer (") + kBundle + ") is not built: looked in " + FF_REPORT_BUILD_DIR +
                     " and " + FF_REPORT_INSTALL_DIR + "; install its packages (bash setup.sh does: npm ci in core/report/web) and rebuild");
}

std::string index_html(const nlohmann::json& R) {
  const std::string title = "fingerforge " + R.at("kind").get<std::string>() + " report: " + R.at("summary").at("scenario").get<std::string>();
  return "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" + xml_escape(title) +
         "</title>\n<link rel=\"icon\" href=\"data:,\">\n<link rel=\"stylesheet\" href=\"" + kStyle +
         "\">\n</head>\n<body>\n<div id=\"app\"></div>\n<noscript>This report needs JavaScript.</noscript>\n"
         "<script src=\"report-data.js\"></script>\n<script src=\"" + kBundle + "\"></script>\n</body>\n</html>\n";
}

// Rebuilds DIR/report/ with a fresh replay of one sweep grasp (--replay AXIS=OFFSET).
void add_sweep_replay(const fs::path& dir, const std::string& term) {
  const nlohmann::json src = read_json(dir / "source.json");
  const std::string kind = src.at("kind").get<std::string>();
  const fs::path csv = kind == "design" ? dir / "alignment" / "grasps.csv" : dir / "grasps.csv";
  if (kind != "design" && kind != "align") throw InputError("--replay: a " + kind + " run has no sweep grasps to replay");
  if (!fs::exists(csv)) throw InputError("--replay: " + csv.string() + " not found: this run made no alignment sweeps");
  const auto eq = term.find('=');
  const std::optional<double> want = eq == std::string::npos ? std::nullopt : parse_number(term.substr(eq + 1));
  if (!want) throw InputError("--replay '" + term + "': AXIS=OFFSET expected, e.g. x=1.5 (mm) or thz=-10 (deg)");
  const std::string axis = term.substr(0, eq);
  // the row of the run's table nearest to the offset asked for
  std::optional<std::size_t> row;
  double row_offset = 0, best = INFINITY;
  std::size_t k = 0;
  std::string outcome;
  for (const auto& r : read_csv(csv)) {
    if (r.at("axis") != axis) continue;
    const double off = number_of(r, "offset", csv);
    if (std::abs(off - *want) < best) best = std::abs(off - *want), row = k, row_offset = off, outcome = r.at("outcome");
    ++k;
  }
  if (!row) throw InputError("--replay '" + term + "': the run swept no axis '" + axis + "' (" + csv.string() + ")");
  SessionOptions o;
  const nlohmann::json& so = src.at("session");
  o.scenario = so.at("scenario").get<std::string>();
  o.engine = so.at("engine").get<std::string>();
  o.engine_set = so.at("engine_set").get<std::vector<std::string>>();
  o.alignment_weights = so.value("alignment_weights", std::string());
  o.seed = so.at("seed").get<long>();
  o.method = so.at("method").get<std::string>();
  o.params = so.at("params").get<std::vector<std::string>>();
  o.fingers_dir = so.at("fingers_dir").get<std::string>();
  o.base_by_default = so.at("base_by_default").get<bool>();
  Session session(o);
  std::optional<GraspSample> sample;
  for (const GraspSample& g : sweep_grasps(session.scenario.X_OT_nominal, session.scenario.sweeps))
    if (g.axis == axis && (!sample || std::abs(g.offset - row_offset) < std::abs(sample->offset - row_offset))) sample = g;
  if (!sample) throw InputError("--replay: the scenario " + o.scenario + " has no sweep along '" + axis + "' any more");
  const ReplayRequest r{sweep_replay_id(axis, *row), "",
                        {{"kind", "sweep"}, {"axis", axis}, {"offset", sample->offset}, {"row", *row}}, sample->X_OT};
  GraspRecord rec;
  nlohmann::json traj = record_trajectory(session, r, &rec);
  traj["label"] = sweep_label(axis, sample->offset, rec);  // known once simulated
  fs::create_directories(dir / "replays");
  write_file_atomic(dir / "replays" / (r.id + ".json"), traj.dump() + "\n");
  std::printf("replay of %s = %g recorded: %s (the run's table says %s)\n", axis.c_str(), sample->offset, to_string(rec.outcome),
              outcome.c_str());
  if (outcome != to_string(rec.outcome))
    log("warning: the replay's outcome differs from the run's: the scenario, the fingers or the build changed since the run");
}

}  // namespace

void write_report_sources(const fs::path& dir, const std::string& kind, const SessionOptions& options, const Session& session,
                          double wall_s, bool fingers_in_dir) {
  if (!writes_outputs()) return;
  const Scenario& s = session.scenario;
  const GraspModel& m = *session.model;
  fs::create_directories(dir / "scene");
  struct Body {
    const char* name;
    const TriMesh* mesh;
    std::string file;
    const char* colour;
    double opacity;
  };
  TriMesh fixture;
  if (s.fixture.mesh) fixture = load_solid(*s.fixture.mesh, "fixture");
  std::vector<Body> bodies{{"fixture", s.fixture.mesh ? &fixture : nullptr, "fixture.stl", "#c8b48a", 1.0},
                           {"object", &session.object, "object.stl", "#4682b4", 1.0},
                           {"gripper-base", &m.base_mesh, "gripper-base.stl", "#707880", 0.55},
                           {"finger-left", &m.fingers.left, fingers_in_dir ? "../left.stl" : "left.stl", "#f08c28", 1.0},
                           {"finger-right", &m.fingers.right, fingers_in_dir ? "../right.stl" : "right.stl", "#f08c28", 1.0}};
  nlohmann::json list = nlohmann::json::array();
  for (const Body& b : bodies) {
    if (b.mesh && b.file.rfind("../", 0) != 0) write_stl(dir / "scene" / b.file, *b.mesh);
    list.push_back({{"name", b.name}, {"file", b.mesh ? nlohmann::json(b.file) : nlohmann::json(nullptr)}, {"colour", b.colour},
                    {"opacity", b.opacity}});
  }
  const Pose X_WT = s.object.X_WO * s.X_OT_nominal;
  const nlohmann::json start{pose7(s.fixture.X_WF), pose7(s.object.X_WO), pose7(X_WT * m.X_TG), pose7(X_WT * m.X_TFl_open),
                             pose7(X_WT * m.X_TFr_open)};
  write_file_atomic(dir / "scene" / "scene.json",
                    nlohmann::json{{"bodies", list},
                                   {"ground_plane", !s.fixture.mesh},
                                   {"X_WB_start", start},
                                   {"units", "STL in mm in each body's frame; X_WB_start: [x, y, z (mm), qw, qx, qy, qz]"}}
                            .dump(2) + "\n");
  nlohmann::json src{{"format", "fingerforge-run"},
                     {"version", kReportVersion},
                     {"kind", kind},
                     {"command_line", g_command_line},
                     {"scenario_name", s.name},
                     {"engine", session.engine_name},
                     {"fingers", {{"method", m.fingers.method}, {"parameters", m.fingers.params}}},
                     {"build", FF_BUILD_ID},
                     {"created_utc", utc_now()},
                     {"session",
                      {{"scenario", fs::absolute(options.scenario).string()},
                       {"engine", options.engine},
                       {"engine_set", options.engine_set},
                       {"alignment_weights", options.alignment_weights},
                       {"seed", static_cast<long>(session.seed)},
                       {"method", options.method},
                       {"params", options.params},
                       {"fingers_dir", options.fingers_dir.empty() ? "" : fs::absolute(options.fingers_dir).string()},
                       {"base_by_default", options.base_by_default}}},
                     {"timings", {{"wall_s", wall_s}, {"threads", session.threads}}}};
  write_file_atomic(dir / "source.json", src.dump(2) + "\n");
}

fs::path build_report(const fs::path& dir) {
  const fs::path index = dir / "report" / "index.html";
  if (!writes_outputs()) return index;
  const fs::path assets = assets_dir();
  const nlohmann::json R = report_data(dir);
  // Built beside, then renamed into place: a report is never half written.
  const fs::path tmp = dir / (".report.tmp-" + std::to_string(::getpid()));
  const fs::path old = dir / (".report.old-" + std::to_string(::getpid()));
  fs::remove_all(tmp);
  try {
    fs::create_directories(tmp);
    fs::copy_file(assets / kBundle, tmp / kBundle);
    fs::copy_file(assets / kStyle, tmp / kStyle);
    write_file_atomic(tmp / "report-data.js", "// written by fingerforge; read by fingerforge-report.js\nwindow.FF_REPORT = " +
                                                  R.dump() + ";\n");
    write_file_atomic(tmp / "index.html", index_html(R));
    if (fs::exists(dir / "report")) fs::rename(dir / "report", old);
    fs::rename(tmp, dir / "report");
    fs::remove_all(old);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
  return index;
}

void finish_report(const fs::path& dir, bool stdout_is_json) {
  if (!writes_outputs()) return;
  try {
    const fs::path index = build_report(dir);
    if (stdout_is_json) log("report: " + index.string());
    else std::printf("report: %s\n", index.c_str());
  } catch (const std::exception& e) {
    log(std::string("warning: report not written: ") + e.what());
  }
}

Command add_report_command(CLI::App& app) {
  auto* sub = app.add_subcommand("report", "Build (again) the HTML report of a design, evaluate, align or compare folder");
  auto dir = std::make_shared<std::string>();
  auto replays = std::make_shared<std::vector<std::string>>();
  sub->add_option("DIR", *dir, "The folder the run wrote (-o DIR)")->required();
  sub->add_option("--replay", *replays,
                  "Record the sweep grasp AXIS=OFFSET (mm or deg; the nearest one of the run) and add its replay (repeatable)");
  return {sub, [=] {
            if (!fs::is_directory(*dir)) throw InputError(*dir + ": not a folder");
            for (const std::string& r : *replays) add_sweep_replay(*dir, r);
            std::printf("report: %s\n", build_report(*dir).c_str());
            return kExitOk;
          }};
}

}  // namespace ff::cli
