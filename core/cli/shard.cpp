#include "shard.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <map>

#include "fingerforge/sdk/error.hpp"
#include "fingerforge/mesh_io.hpp"
#include "fingerforge/sdk/number_text.hpp"
#include "fingerforge/record_io.hpp"

#ifndef FF_BUILD_ID
#define FF_BUILD_ID "unknown"
#endif

namespace ff::cli {

using nlohmann::json;

std::string build_id() { return FF_BUILD_ID; }

namespace {
std::string hex(std::uint64_t v) {
  char h[17];
  std::snprintf(h, sizeof h, "%016llx", static_cast<unsigned long long>(v));
  return h;
}
}  // namespace

ShardSpec parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  const std::optional<double> i = slash == std::string::npos ? std::nullopt : parse_number(text.substr(0, slash));
  const std::optional<double> n = slash == std::string::npos ? std::nullopt : parse_number(text.substr(slash + 1));
  if (!i || !n || *i != static_cast<int>(*i) || *n != static_cast<int>(*n) || *n < 1 || *i < 1 || *i > *n)
    throw InputError("--shard '" + text + "': i/N with whole numbers 1 <= i <= N expected, e.g. --shard 2/8");
  return {static_cast<int>(*i), static_cast<int>(*n)};
}

ShardRunner::ShardRunner(ShardSpec spec, std::vector<std::string> argv) : spec_(spec), argv_(std::move(argv)) {}

std::vector<GraspRecord> ShardRunner::run(const BatchJob& job) {
  ++batches_;
  std::vector<std::size_t> mine;
  for (std::size_t k = static_cast<std::size_t>(spec_.index - 1); k < job.size; k += static_cast<std::size_t>(spec_.count))
    mine.push_back(k);
  BatchJob part = job;
  part.size = mine.size();
  part.simulate = [&](std::size_t j) { return job.simulate(mine[j]); };
  part.progress = job.progress;
  std::vector<GraspRecord> recs = run_on_threads(part);
  lines_.push_back(json{{"batch", batches_}, {"size", job.size}, {"fingerprint", hex(job.fingerprint)}}.dump());
  for (std::size_t j = 0; j < mine.size(); ++j)
    lines_.push_back("{\"batch\":" + std::to_string(batches_) + ",\"i\":" + std::to_string(mine[j]) +
                     ",\"record\":" + record_to_json_line(recs[j]) + "}");
  simulated_ += mine.size();
  // The others' slots: the command goes on with them, but its outputs are switched off.
  std::vector<GraspRecord> out(job.size);
  for (std::size_t j = 0; j < mine.size(); ++j) out[mine[j]] = std::move(recs[j]);
  return out;
}

std::string ShardRunner::write(const std::string& path) const {
  std::string text = json{{"fingerforge_shard", 1}, {"build", build_id()}, {"argv", argv_}, {"shard", spec_.index},
                          {"of", spec_.count}}
                         .dump() +
                     "\n";
  for (const std::string& l : lines_) text += l + "\n";
  const bool was = writes_outputs();
  set_writes_outputs(true);  // the shard file is this run's one output
  write_file_atomic(path, text);
  set_writes_outputs(was);
  return "shard " + std::to_string(spec_.index) + "/" + std::to_string(spec_.count) + ": " + std::to_string(simulated_) +
         " grasps of " + std::to_string(batches_) + " batch(es) written to " + path;
}

namespace {

struct ShardBatch {
  std::size_t size = 0;
  std::string fingerprint;
  std::vector<GraspRecord> records;
  std::vector<char> seen;
};

class MergeRunner final : public BatchRunner {
 public:
  explicit MergeRunner(std::vector<ShardBatch> batches) : batches_(std::move(batches)) {}
  std::vector<GraspRecord> run(const BatchJob& job) override {
    const std::size_t k = next_++;
    if (k >= batches_.size())
      throw InputError("merge: the command runs more grasp batches than the shards hold (" + std::to_string(batches_.size()) +
                       "): the shards were made by another version of the command or its inputs");
    ShardBatch& b = batches_[k];
    if (b.size != job.size || b.fingerprint != hex(job.fingerprint))
      throw InputError("merge: batch " + std::to_string(k + 1) + " of the shards (" + std::to_string(b.size) + " grasps, fingerprint " +
                       b.fingerprint + ") is not the batch this command computes (" + std::to_string(job.size) + " grasps, " +
                       hex(job.fingerprint) + "): the scenario, its meshes, the fingers, the seed or the engine changed since the shards ran");
    if (job.progress) job.progress(job.size);
    return std::move(b.records);
  }

 private:
  std::vector<ShardBatch> batches_;
  std::size_t next_ = 0;
};

}  // namespace

MergedShards read_shards(const std::vector<std::string>& files) {
  if (files.empty()) throw InputError("merge: no shard files given");
  MergedShards m;
  std::string build;
  int of = 0;
  std::map<int, std::string> by_index;
  std::vector<ShardBatch> batches;
  for (const std::string& f : files) {
    std::ifstream in(f);
    if (!in) throw InputError(f + ": cannot open the shard file");
    std::string line;
    int lineno = 0;
    while (std::getline(in, line)) {
      ++lineno;
      const std::string where = f + ":" + std::to_string(lineno);
      json j;
      try {
        j = json::parse(line);
      } catch (const std::exception& e) {
        throw InputError(where + ": not a line of a shard file (" + e.what() + ")");
      }
      if (lineno == 1) {
        if (!j.contains("fingerforge_shard") || j.value("fingerforge_shard", 0) != 1)
          throw InputError(where + ": not a fingerforge shard file (its first line is not a version 1 shard header)");
        const int index = j.at("shard").get<int>(), count = j.at("of").get<int>();
        const auto argv = j.at("argv").get<std::vector<std::string>>();
        if (by_index.empty()) {
          build = j.at("build").get<std::string>();
          of = count;
          m.argv = argv;
        } else {
          const std::string first = by_index.begin()->second;
          if (j.at("build").get<std::string>() != build)
            throw InputError(where + ": made by build " + j.at("build").get<std::string>() + ", " + first + " by build " + build +
                             "; shards of one run come from one build");
          if (count != of)
            throw InputError(where + ": a shard of " + std::to_string(count) + ", " + first + " one of " + std::to_string(of) +
                             "; the slicing must be the same");
          if (argv != m.argv)
            throw InputError(where + ": made by another command than " + first +
                             " (its arguments differ: another scenario, seed, engine or option)");
        }
        if (by_index.count(index)) throw InputError(where + ": shard " + std::to_string(index) + " given twice (also " + by_index[index] + ")");
        by_index[index] = f;
        continue;
      }
      if (j.contains("fingerprint")) {
        const std::size_t k = j.at("batch").get<std::size_t>();
        if (k < 1) throw InputError(where + ": batch numbers start at 1");
        if (batches.size() < k) batches.resize(k);
        ShardBatch& b = batches[k - 1];
        const std::size_t size = j.at("size").get<std::size_t>();
        const std::string fp = j.at("fingerprint").get<std::string>();
        if (b.records.empty()) {
          b.size = size;
          b.fingerprint = fp;
          b.records.resize(size);
          b.seen.assign(size, 0);
        } else if (b.size != size || b.fingerprint != fp) {
          throw InputError(where + ": batch " + std::to_string(k) + " is not the batch of the other shards (" + std::to_string(size) +
                           " grasps, fingerprint " + fp + " against " + std::to_string(b.size) + ", " + b.fingerprint +
                           "): made from other inputs");
        }
        continue;
      }
      const std::size_t k = j.at("batch").get<std::size_t>(), i = j.at("i").get<std::size_t>();
      if (k < 1 || k > batches.size() || i >= batches[k - 1].size)
        throw InputError(where + ": record " + std::to_string(i) + " of batch " + std::to_string(k) + " outside the batches announced");
      ShardBatch& b = batches[k - 1];
      if (b.seen[i]) throw InputError(where + ": grasp " + std::to_string(i) + " of batch " + std::to_string(k) + " is in two shards");
      b.seen[i] = 1;
      b.records[i] = record_from_json_line(j.at("record").dump(), where);
    }
    if (lineno == 0) throw InputError(f + ": empty, not a shard file");
  }
  if (build != build_id())
    throw InputError(by_index.begin()->second + ": made by build " + build + ", this program is " + build_id() +
                     "; merge with the build that ran the shards");
  for (int i = 1; i <= of; ++i)
    if (!by_index.count(i))
      throw InputError("merge: shard " + std::to_string(i) + "/" + std::to_string(of) + " is missing (given: " +
                       std::to_string(by_index.size()) + " of " + std::to_string(of) + ")");
  for (std::size_t k = 0; k < batches.size(); ++k)
    for (std::size_t i = 0; i < batches[k].size; ++i)
      if (!batches[k].seen[i])
        throw InputError("merge: grasp " + std::to_string(i) + " of batch " + std::to_string(k + 1) + " is in no shard");
  m.runner = std::make_shared<MergeRunner>(std::move(batches));
  return m;
}

}  // namespace ff::cli
