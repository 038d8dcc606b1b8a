#include "replays.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <map>
#include <mutex>
#include <optional>
#include <cmath>
#include <thread>

#include "fingerforge/grasp_sets.hpp"
#include "fingerforge/mesh_io.hpp"
#include "fingerforge/units.hpp"

namespace ff::cli {
namespace {

// Fixed decimals keep a trajectory file small (0.1 µm, 1e-7 of a unit quaternion, 0.1 mN are
// far below what a replay shows) and identical between identical runs.
double rounded(double v, double unit) { return std::round(v / unit) * unit; }

nlohmann::json contact_row(const Contact& c) {
  const Vec3 p = c.p_W * units::kMToMm;
  return {c.body_a, c.body_b, rounded(p.x(), 1e-4), rounded(p.y(), 1e-4), rounded(p.z(), 1e-4),
          rounded(c.n_W.x(), 1e-6), rounded(c.n_W.y(), 1e-6), rounded(c.n_W.z(), 1e-6),
          rounded(c.depth_m * units::kMToMm, 1e-5), rounded(c.f_a_W.x(), 1e-4), rounded(c.f_a_W.y(), 1e-4),
          rounded(c.f_a_W.z(), 1e-4)};
}

}  // namespace

nlohmann::json pose7(const Pose& X) {
  const Eigen::Quaterniond q(X.linear());
  const Vec3 p = X.translation() * units::kMToMm;
  return {rounded(p.x(), 1e-4), rounded(p.y(), 1e-4), rounded(p.z(), 1e-4), rounded(q.w(), 1e-7),
          rounded(q.x(), 1e-7), rounded(q.y(), 1e-7), rounded(q.z(), 1e-7)};
}

std::string sweep_label(const std::string& axis, double offset, const GraspRecord& r) {
  char b[160];
  std::snprintf(b, sizeof b, "sweep %s = %g %s (%s%s%s)", axis.c_str(), offset, axis_unit(axis).c_str(),
                to_string(r.outcome), r.outcome == Outcome::Failure ? ", " : "",
                r.outcome == Outcome::Failure ? r.reason_class().c_str() : "");
  return b;
}

nlohmann::json record_trajectory(const Session& session, const ReplayRequest& request, GraspRecord* record) {
  nlohmann::json frames = nlohmann::json::array();
  const FrameSink sink = [&](const TrajectoryFrame& f) {
    nlohmann::json poses = nlohmann::json::array();
    for (const Pose& X : f.X_WB) poses.push_back(pose7(X));
    nlohmann::json cs = nlohmann::json::array();
    for (const Contact& c : f.contacts) cs.push_back(contact_row(c));
    frames.push_back({{"t_s", rounded(f.t_s, 1e-6)}, {"phase", f.phase}, {"X_WB", poses}, {"contacts", cs}});
  };
  const GraspRecord rec = session.simulator->run(request.X_OT, sink);
  if (record) *record = rec;
  nlohmann::json r = record_json(rec, session);
  r.erase("wall_ms");  // the only field two identical runs do not share
  return {{"format", kTrajectoryFormat},
          {"version", kTrajectoryVersion},
          {"units",
           {{"length", "mm"}, {"force", "N"}, {"time", "s"},
            {"X_WB", "[x, y, z, qw, qx, qy, qz]: each body's frame in the world frame W, z up"},
            {"contacts", "[body_a, body_b, px, py, pz, nx, ny, nz, depth_mm, fx, fy, fz]: point and normal in W, "
                         "force on body_a"}}},
          {"bodies", {"fixture", "object", "gripper-base", "finger-left", "finger-right"}},
          {"id", request.id},
          {"label", request.label},
          {"grasp", request.grasp},
          {"X_OT", pose7(request.X_OT)},
          {"record", r},
          {"frames", frames}};
}

void record_replays(const Session& session, const std::vector<ReplayRequest>& requests, const std::filesystem::path& dir) {
  if (requests.empty() || !writes_outputs()) return;
  std::vector<std::string> texts(requests.size());
  std::atomic<std::size_t> next{0};
  const unsigned n = std::max(1u, std::min<unsigned>(session.threads > 0 ? session.threads : std::thread::hardware_concurrency(),
                                                     static_cast<unsigned>(requests.size())));
  std::vector<std::thread> pool;
  std::exception_ptr error;
  std::mutex error_mutex;
  for (unsigned t = 0; t < n; ++t)
    pool.emplace_back([&] {
      for (std::size_t i; (i = next++) < requests.size();) {
        try {
          texts[i] = record_trajectory(session, requests[i]).dump() + "\n";
        } catch (...) {
          const std::lock_guard<std::mutex> lock(error_mutex);
          if (!error) error = std::current_exception();
        }
      }
    });
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  std::filesystem::create_directories(dir);
  for (std::size_t i = 0; i < requests.size(); ++i) write_file_atomic(dir / (requests[i].id + ".json"), texts[i]);
}

ReplayRequest nominal_replay(const Session& session) {
  return {"nominal", "nominal grasp", {{"kind", "nominal"}}, session.scenario.X_OT_nominal};
}

std::vector<ReplayRequest> evaluation_replays(const std::vector<Pose>& grasps, const std::vector<GraspRecord>& records) {
  std::vector<ReplayRequest> out;
  if (grasps.empty() || grasps.size() != records.size()) return out;
  std::optional<std::size_t> best, worst;
  for (std::size_t i = 0; i < records.size(); ++i) {
    const GraspRecord& r = records[i];
    if (r.held() && (!best || r.outcome < records[*best].outcome ||
                     (r.outcome == records[*best].outcome && r.error_mm + r.error_deg < records[*best].error_mm + records[*best].error_deg)))
      best = i;
    const auto badness = [&](const GraspRecord& x) {
      // dropped first (what fingers exist to prevent), then other failures, then pose error
      if (x.outcome == Outcome::Failure) return x.reason_class() == reason::kDropped ? 2e9 : 1e9;
      return x.error_mm + x.error_deg;
    };
    if (!worst || badness(r) > badness(records[*worst])) worst = i;
  }
  auto request = [&](std::size_t i, const char* id, const char* what) {
    const GraspRecord& r = records[i];
    std::string label = std::string(what) + " of the evaluation set (grasp " + std::to_string(i + 1) + ": " + to_string(r.outcome);
    if (r.outcome == Outcome::Failure) label += ", " + r.reason_class();
    label += ")";
    return ReplayRequest{id, label, {{"kind", "evaluation"}, {"index", i}}, grasps[i]};
  };
  if (best) out.push_back(request(*best, "evaluation-best", "best"));
  if (worst && worst != best) out.push_back(request(*worst, "evaluation-worst", "worst"));
  return out;
}

std::string sweep_replay_id(const std::string& axis, std::size_t k) { return "align-" + axis + "-" + std::to_string(k); }

std::vector<ReplayRequest> sweep_replays(const std::vector<GraspSample>& samples, const std::vector<GraspRecord>& records) {
  std::vector<ReplayRequest> out;
  std::map<std::string, std::size_t> rows;  // grasps seen so far per axis
  struct Pick {
    std::size_t i = 0, k = 0;
    bool set = false;
  };
  std::map<std::string, std::array<Pick, 3>> picks;  // per axis, per outcome
  for (std::size_t i = 0; i < samples.size() && i < records.size(); ++i) {
    const std::size_t k = rows[samples[i].axis]++;
    const int o = static_cast<int>(records[i].outcome);
    Pick& p = picks[samples[i].axis][o];
    const double d = std::abs(samples[i].offset), d_old = std::abs(samples[p.i].offset);
    const bool better = records[i].outcome == Outcome::Success ? d > d_old : d < d_old;
    if (!p.set || better) p = {i, k, true};
  }
  for (const auto& [axis, per_outcome] : picks)
    for (const Pick& p : per_outcome) {
      if (!p.set) continue;
      const GraspRecord& r = records[p.i];
      nlohmann::json g{{"kind", "sweep"}, {"axis", axis}, {"offset", samples[p.i].offset}, {"row", p.k}};
      out.push_back({sweep_replay_id(axis, p.k), sweep_label(axis, samples[p.i].offset, r), g, samples[p.i].X_OT});
    }
  return out;
}

}  // namespace ff::cli
