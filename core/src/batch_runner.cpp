#include "fingerforge/batch_runner.hpp"

#include <algorithm>
#include <atomic>
#include <mutex>

#include "parallel.hpp"

namespace ff {

int batch_threads(int threads) { return threads > 0 ? threads : std::max(1, static_cast<int>(tbb::info::default_concurrency())); }

namespace {
std::shared_ptr<BatchRunner>& installed() {
  static std::shared_ptr<BatchRunner> r;
  return r;
}
}  // namespace

std::vector<GraspRecord> run_on_threads(const BatchJob& job) {
  std::vector<GraspRecord> out(job.size);
  std::atomic<std::size_t> done{0};
  std::mutex progress_mutex;
  parallel_for_index(job.size, job.threads, [&](std::size_t i) {
    out[i] = job.simulate(i);
    const std::size_t d = ++done;
    if (job.progress) {
      std::lock_guard lock(progress_mutex);
      job.progress(d);
    }
  });
  return out;
}

void set_batch_runner(std::shared_ptr<BatchRunner> runner) { installed() = std::move(runner); }
BatchRunner* batch_runner() { return installed().get(); }
bool agreed(bool local) { return installed() ? installed()->agree(local) : local; }

}  // namespace ff
