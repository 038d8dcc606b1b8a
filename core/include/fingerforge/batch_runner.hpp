// Where a batch of grasps runs. By default on this process's threads; a program can install
// another runner for the whole process — MPI ranks, one shard of a job array, or records read
// back from shards — and every batch (simulate --perturb, evaluate, align, compare, design)
// goes through it unchanged, because all of them call GraspSimulator::run_batch.
//
// A runner must return the records in grasp order, whoever simulated them, so that what a
// command writes never depends on where its grasps ran.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "fingerforge/grasp_record.hpp"

namespace ff {

struct BatchJob {
  std::size_t size = 0;  ///< grasps in the batch, indices [0, size)
  int threads = 0;       ///< this process's threads (0: all cores)
  /// Simulates grasp i; thread-safe, deterministic (same i → same record on any process).
  std::function<GraspRecord(std::size_t)> simulate;
  /// Called with the number of records done so far (from any thread, never concurrently).
  std::function<void(std::size_t done)> progress;
  /// Content hash of what the batch computes (model, engine, settings, grasps): processes that
  /// cooperate on a batch, or shards merged later, must agree on it.
  std::uint64_t fingerprint = 0;
};

class BatchRunner {
 public:
  virtual ~BatchRunner() = default;
  virtual std::vector<GraspRecord> run(const BatchJob& job) = 0;
  /// A decision that depends on this process's clock (a wall-time limit), made the same on
  /// every process that runs the command together: MPI ranks take rank 0's.
  virtual bool agree(bool local) { return local; }
};

/// The threads a batch asked for `threads` (0: all cores) runs on in this process: `threads`, or
/// every core TBB may use here (at least 1; under mpirun, those the rank is bound to).
int batch_threads(int threads);

/// The records of job on this process's threads (the default runner).
std::vector<GraspRecord> run_on_threads(const BatchJob& job);

/// Installs the process-wide runner (null: back to threads). Not thread-safe: set it before
/// any batch runs.
void set_batch_runner(std::shared_ptr<BatchRunner> runner);
BatchRunner* batch_runner();  ///< null: threads
/// `local`, or what the installed runner agrees on (see BatchRunner::agree).
bool agreed(bool local);

}  // namespace ff
