#include "fingerforge/design.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "fingerforge/batch_runner.hpp"
#include "fingerforge/sdk/error.hpp"
#include "fingerforge/mesh_io.hpp"

namespace ff {

DesignSpace::DesignSpace(std::vector<ParamSpec> all) : specs(std::move(all)) {
  for (std::size_t i = 0; i < specs.size(); ++i)
    if (!specs[i].fixed && specs[i].max > specs[i].min) free.push_back(i);
}

std::vector<double> DesignSpace::to_unit(const ParamValues& v) const {
  std::vector<double> x;
  for (std::size_t i : free) {
    const ParamSpec& p = specs[i];
    const auto it = v.find(p.name);
    const double value = it == v.end() ? p.start : it->second;
    x.push_back((value - p.min) / (p.max - p.min));
  }
  return x;
}

ParamValues DesignSpace::from_unit(const std::vector<double>& x) const {
  ParamValues v;
  for (const ParamSpec& p : specs) v[p.name] = p.start;
  for (std::size_t k = 0; k < free.size(); ++k) {
    const ParamSpec& p = specs[free[k]];
    // Points outside the box (an optimizer that does not respect bounds) are refused by
    // resolve_values as out of bounds, which scores Q = 0.
    v[p.name] = p.min + x[k] * (p.max - p.min);
  }
  return v;
}

namespace {

nlohmann::json entry_json(const JournalEntry& e) {
  return {{"k", e.k},          {"x", e.x},           {"params", e.params}, {"Q", e.Q}, {"score", std::isnan(e.score) ? e.Q : e.score},
          {"indices", e.indices}, {"counts", e.counts}, {"refused", e.refused}, {"wall_s", e.wall_s}};
}

JournalEntry entry_from(const nlohmann::json& j) {
  JournalEntry e;
  e.k = j.at("k").get<int>();
  e.x = j.at("x").get<std::vector<double>>();
  e.params = j.at("params").get<ParamValues>();
  e.Q = j.at("Q").get<double>();
  // journals written before quality.objective scored by Q
  e.score = j.contains("score") && j["score"].is_number() ? j["score"].get<double>() : e.Q;
  e.indices = j.at("indices").get<std::map<std::string, double>>();
  e.counts = j.at("counts").get<std::map<std::string, int>>();
  e.refused = j.at("refused").get<std::string>();
  e.wall_s = j.at("wall_s").get<double>();
  return e;
}

}  // namespace

Journal::Journal(const std::filesystem::path& file, bool resume) : file_(file) {
  if (!resume) {
    if (!writes_outputs()) return;
    std::error_code ec;
    std::filesystem::remove(file_, ec);
    return;
  }
  std::ifstream in(file_);
  if (!in) throw InputError(file_.string() + ": no journal to resume from");
  std::string line;
  int lineno = 0;
  std::string kept;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
      entries_.push_back(entry_from(j));
    } catch (const std::exception& e) {
      if (in.peek() == std::char_traits<char>::eof()) break;  // a torn last line: the kill hit the write
      throw InputError(file_.string() + ":" + std::to_string(lineno) + ": not a journal entry (" + e.what() + ")");
    }
    if (entries_.back().k != static_cast<int>(entries_.size()) - 1)
      throw InputError(file_.string() + ":" + std::to_string(lineno) + ": entry k = " + std::to_string(entries_.back().k) +
                       " out of order; expected " + std::to_string(entries_.size() - 1));
    kept += line + "\n";
  }
  // Rewrite without a torn tail so that appends start on a fresh line.
  if (!writes_outputs()) return;
  const std::filesystem::path tmp = file_.string() + ".tmp";
  { std::ofstream(tmp, std::ios::binary) << kept; }
  std::filesystem::rename(tmp, file_);
}

const JournalEntry* Journal::find(const std::vector<double>& x) const {
  for (const JournalEntry& e : entries_)
    if (e.x == x) return &e;
  return nullptr;
}

void Journal::append(const JournalEntry& e) {
  if (!writes_outputs()) {
    entries_.push_back(e);
    return;
  }
  const std::string line = entry_json(e).dump() + "\n";
  const int fd = ::open(file_.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd < 0) throw RuntimeError(file_.string() + ": cannot open the journal for writing");
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(fd, line.data() + done, line.size() - done);
    if (n <= 0) {
      ::close(fd);
      throw RuntimeError(file_.string() + ": cannot write the journal (disk full?)");
    }
    done += static_cast<std::size_t>(n);
  }
  ::fsync(fd);
  ::close(fd);
  entries_.push_back(e);
}

DesignEvaluator make_evaluator(const Scenario& s, const TriMesh& object, const FingerMethod& method, const Engine& engine,
                               const std::map<std::string, std::string>& engine_settings, const EvaluationSets& sets,
                               int threads) {
  return [&s, &object, &method, &engine, engine_settings, &sets, threads](const ParamValues& values) {
    const auto t0 = std::chrono::steady_clock::now();
    JournalEntry e;
    e.params = values;
    try {
      const GeneratedFingers g = generate_fingers(method, s, object, values);
      const auto model = std::make_shared<const GraspModel>(compile_model(s, g.pair, &object));
      const GraspSimulator sim(engine, model, engine_settings);
      const Evaluation ev = evaluate_design(sim, sets, threads);
      e.Q = ev.quality.Q;
      e.score = ev.quality.score;
      e.indices = ev.quality.index;
      e.counts = ev.quality.evaluation.by_reason;
    } catch (const InvalidDesign& err) {
      e.Q = e.score = 0;
      e.refused = err.what();
    }
    e.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return e;
  };
}

std::vector<std::string> strategy_phases(const std::string& algorithm) {
  std::vector<std::string> phases;
  for (std::size_t a = 0; a <= algorithm.size();) {
    const std::size_t b = std::min(algorithm.find('+', a), algorithm.size());
    phases.push_back(algorithm.substr(a, b - a));
    a = b + 1;
  }
  return phases;
}

DesignResult run_design(const DesignSpace& space, const ParamValues& start, const Optimizer& optimizer,
                        const DesignSettings& settings, const DesignEvaluator& evaluate, Journal& journal,
                        const std::function<void(const JournalEntry&, const JournalEntry&, bool)>& progress) {
  struct BudgetSpent {};
  struct PhaseSpent {};
  struct TimeSpent {};
  const std::vector<std::string> phases = strategy_phases(settings.algorithm);
  if (phases.size() > 2) throw InputError("algorithm '" + settings.algorithm + "': at most two phases (a+b)");
  int phase_end = settings.budget;  // journal entries at which the running phase stops
  const auto t_start = std::chrono::steady_clock::now();
  DesignResult r;
  std::optional<JournalEntry> best;
  const int initial = static_cast<int>(journal.entries().size());
  std::vector<bool> replayed_k(static_cast<std::size_t>(initial), false);
  auto objective = [&](const std::vector<double>& x) {
    JournalEntry e;
    bool replayed = false;
    // (an entry a later phase journaled is not this phase's: the phase ends where it ended)
    if (const JournalEntry* known = journal.find(x); known && known->k < phase_end) {
      // journaled by a run that was stopped, or proposed again by the optimizer in this run
      e = *known;
      if (known->k < initial && !replayed_k[static_cast<std::size_t>(known->k)]) {
        replayed_k[static_cast<std::size_t>(known->k)] = true;
        replayed = true;
        ++r.replayed;
      }
    } else {
      if (static_cast<int>(journal.entries().size()) >= settings.budget) throw BudgetSpent{};
      if (static_cast<int>(journal.entries().size()) >= phase_end) throw PhaseSpent{};
      // The wall-time limit is checked here, not inside the optimizer, and through agreed():
      // processes that run one design together (MPI ranks) must stop at the same evaluation.
      const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
      if (settings.max_time_s > 0 && agreed(elapsed_s > settings.max_time_s)) throw TimeSpent{};
      e = evaluate(space.from_unit(x));
      if (std::isnan(e.score)) e.score = e.Q;
      e.k = static_cast<int>(journal.entries().size());
      e.x = x;
      journal.append(e);
    }
    if (!best || e.score > best->score) best = e;
    if (progress) progress(e, *best, replayed);
    return e.score;
  };
  const std::vector<double> x0 = space.to_unit(start);
  objective(x0);  // the start is always entry 0
  r.start = *journal.find(x0);
  OptimizerProblem p;
  p.x0 = x0;
  p.objective = objective;
  // Repeated points cost nothing but count for the optimizer: allow for them; the journal's
  // budget is what stops the run.
  p.max_evaluations = 4 * settings.budget + 10;
  p.max_time_s = 0;  // see TimeSpent above
  p.x_tolerance = settings.x_tolerance;
  p.initial_step = settings.initial_step;
  p.seed = settings.seed;
  for (std::size_t i = 0; i < phases.size(); ++i) {
    p.algorithm = phases[i];
    const bool last = i + 1 == phases.size();
    phase_end = last ? settings.budget : settings.budget / 2;
    // A later phase starts from the best design so far. On resume the phases replay the same
    // points from the journal, so they end where they ended and the next starts at the same best.
    if (i > 0) p.x0 = best->x;
    try {
      r.stop_reason = optimizer.maximize(p).stop_reason;
    } catch (const PhaseSpent&) {
      r.stop_reason = "budget of evaluations reached";
    } catch (const BudgetSpent&) {
      r.stop_reason = "budget of evaluations reached";
      break;
    } catch (const TimeSpent&) {
      r.stop_reason = "wall-time limit reached";
      break;
    }
  }
  r.best = *best;
  r.evaluations = static_cast<int>(journal.entries().size());
  return r;
}

}  // namespace ff
