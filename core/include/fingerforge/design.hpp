// Optimizing a finger design: the free parameters normalized into the unit box, the journal
// that makes a run resumable, and the loop that evaluates each proposed design.
//
// Resuming: optimizers are deterministic for a seed and a sequence of objective values, so a
// resumed run restarts the optimizer from the beginning and answers every point it proposes
// that the journal already holds (matched exactly) from the journal, without simulating. It
// therefore follows the same path and ends with the same result as an uninterrupted run.
#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "fingerforge/evaluation.hpp"
#include "fingerforge/finger_design.hpp"
#include "fingerforge/sdk/optimizer.hpp"

namespace ff {

/// The parameters the optimizer varies (non-fixed, min < max), in the unit box.
struct DesignSpace {
  std::vector<ParamSpec> specs;   ///< all of the method's parameters
  std::vector<std::size_t> free;  ///< indices into specs of the varied ones
  explicit DesignSpace(std::vector<ParamSpec> all);
  std::vector<double> to_unit(const ParamValues& v) const;
  ParamValues from_unit(const std::vector<double>& x) const;  ///< fixed ones at their start
};

/// One evaluated design, one line of journal.jsonl.
struct JournalEntry {
  int k = 0;                  ///< evaluation number, from 0 (the start values)
  std::vector<double> x;      ///< point in the unit box
  ParamValues params;         ///< in parameter units
  double Q = 0;
  /// What the search maximizes (quality.objective): Q, or the aligned share first. NaN from an
  /// evaluator: Q (run_design fills it in).
  double score = std::numeric_limits<double>::quiet_NaN();
  std::map<std::string, double> indices;
  std::map<std::string, int> counts;  ///< evaluation set outcomes by reason
  std::string refused;        ///< why the design could not be made (Q = 0), or ""
  double wall_s = 0;
};

/// journal.jsonl: appended, flushed and synced after every evaluation; a torn last line (a
/// kill during the write) is ignored when reading.
class Journal {
 public:
  /// Opens (resume: reads the existing entries) or starts a new, empty journal.
  Journal(const std::filesystem::path& file, bool resume);
  const std::vector<JournalEntry>& entries() const { return entries_; }
  const JournalEntry* find(const std::vector<double>& x) const;
  void append(const JournalEntry& e);

 private:
  std::filesystem::path file_;
  std::vector<JournalEntry> entries_;
};

struct DesignSettings {
  /// One algorithm of the optimizer, or two joined by '+' ("direct-l+nelder-mead"): the first
  /// searches for half the budget, the second goes on from the best design the first found.
  std::string algorithm = "nelder-mead";
  int budget = 60;               ///< evaluations, the start included
  double max_time_s = 0;
  double x_tolerance = 1e-3;
  double initial_step = 0.1;     ///< first simplex / trust-region size in the unit box
  std::uint64_t seed = 1;
  int threads = 0;
};

/// The algorithms of a strategy: "a" → {a}; "a+b" → {a, b}.
std::vector<std::string> strategy_phases(const std::string& algorithm);

struct DesignResult {
  JournalEntry start, best;
  int evaluations = 0;        ///< designs evaluated (journal entries)
  int replayed = 0;           ///< of those, answered from the journal on resume
  std::string stop_reason;
};

/// Makes, simulates and scores one design (Q = 0 with the reason when it is refused).
using DesignEvaluator = std::function<JournalEntry(const ParamValues& values)>;
DesignEvaluator make_evaluator(const Scenario& s, const TriMesh& object, const FingerMethod& method, const Engine& engine,
                               const std::map<std::string, std::string>& engine_settings, const EvaluationSets& sets,
                               int threads);

/// Runs the optimizer over the design space, journaling every new evaluation.
/// `progress(entry, best)` after each evaluation (replayed ones too).
DesignResult run_design(const DesignSpace& space, const ParamValues& start, const Optimizer& optimizer,
                        const DesignSettings& settings, const DesignEvaluator& evaluate, Journal& journal,
                        const std::function<void(const JournalEntry&, const JournalEntry&, bool replayed)>& progress = {});

}  // namespace ff
