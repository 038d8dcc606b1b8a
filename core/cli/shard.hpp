// Job arrays without MPI: `--shard i/N` makes a command simulate only the i-th of N disjoint
// slices of each of its grasp batches (grasp indices k with k mod N = i-1) and write those
// records to a shard file (JSON lines) instead of its outputs; `fingerforge merge` reads the N
// shard files and runs the original command again with every batch's records taken from them,
// so it writes exactly what a single run writes. docs/performance.md.
//
// Shard file: line 1 a header {"fingerforge_shard": 1, "build", "argv", "shard", "of"}; then per
// batch a line {"batch": k, "size": n, "fingerprint": "hex"} followed by that batch's records
// {"batch": k, "i": index, "record": {...}} (record_io.hpp: exact).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "fingerforge/batch_runner.hpp"

namespace ff::cli {

/// What built this program (version, commit, compiler, build type): shards of different
/// builds are refused.
std::string build_id();

struct ShardSpec {
  int index = 0;  ///< 1-based
  int count = 0;
};
/// "i/N" with 1 <= i <= N; InputError naming --shard otherwise.
ShardSpec parse_shard(const std::string& text);

/// The runner of a shard run: simulates its slice of each batch, keeps the records, and writes
/// the shard file when the command has finished (write()).
class ShardRunner final : public BatchRunner {
 public:
  ShardRunner(ShardSpec spec, std::vector<std::string> argv);
  std::vector<GraspRecord> run(const BatchJob& job) override;
  /// Writes the shard file atomically; returns a one-line summary.
  std::string write(const std::string& path) const;

 private:
  ShardSpec spec_;
  std::vector<std::string> argv_;
  std::vector<std::string> lines_;
  long batches_ = 0;
  std::size_t simulated_ = 0;
};

/// Reads and cross-checks shard files (same build, argv and slicing; all N present; batches of
/// the same size and fingerprint; every grasp exactly once). InputError naming the file.
struct MergedShards {
  std::vector<std::string> argv;  ///< the command the shards ran, without --shard/--shard-file
  std::shared_ptr<BatchRunner> runner;  ///< hands out each batch's records in order
};
MergedShards read_shards(const std::vector<std::string>& files);

}  // namespace ff::cli
