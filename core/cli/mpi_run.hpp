// Running under `mpirun -np N`: every rank runs the same command on the same inputs, so every
// rank builds the same scenario, fingers and simulator, and the optimizer of `design` takes the
// same steps everywhere. Only grasp batches are shared out: rank 0's manager hands chunks of
// grasp indices to whichever rank asks (dynamic load balancing; rank 0 simulates too, on its own
// threads), collects the records, and sends every rank the whole batch in grasp order. Only
// rank 0 writes files and prints; the others' outputs are switched off. docs/performance.md.
#pragma once

namespace ff::cli {

/// MPI for the life of the program when it was started by mpirun (Open MPI's environment is
/// set); nothing otherwise, and nothing in a build without MPI.
class MpiScope {
 public:
  MpiScope(int& argc, char**& argv);
  ~MpiScope();
  MpiScope(const MpiScope&) = delete;
  MpiScope& operator=(const MpiScope&) = delete;

  bool active() const { return size_ > 1; }
  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Seconds a rank may hold a chunk without answering before the run is ended (0: never).
  void set_timeout_s(double s);
  /// Ends MPI after a successful command (collective: every rank calls it).
  void finalize();

 private:
  int rank_ = 0, size_ = 1;
  bool initialized_ = false, finalized_ = false;
};

}  // namespace ff::cli
