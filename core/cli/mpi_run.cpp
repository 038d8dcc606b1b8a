#include "mpi_run.hpp"

#ifndef FF_WITH_MPI

namespace ff::cli {
MpiScope::MpiScope(int&, char**&) {}
MpiScope::~MpiScope() = default;
void MpiScope::set_timeout_s(double) {}
void MpiScope::finalize() {}
}  // namespace ff::cli

#else

// The C API only: Open MPI's mpi.h would pull in its deprecated C++ bindings otherwise.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common.hpp"
#include "fingerforge/batch_runner.hpp"
#include "fingerforge/sdk/error.hpp"
#include "fingerforge/mesh_io.hpp"
#include "fingerforge/record_io.hpp"

namespace ff::cli {

namespace {

constexpr int kTagRequest = 1;  // worker → manager: its last chunk's records, and "more please"
constexpr int kTagWork = 2;     // manager → worker: [begin, end) of grasp indices; empty: batch done

using Clock = std::chrono::steady_clock;

// The grasps each rank holds, as text a signal handler can write: when mpirun ends the job
// because a rank died, it sends the others SIGTERM, and rank 0 then says what was in flight.
// Two buffers, the published one chosen by an atomic index, so the handler never sees a torn one.
char g_inflight[2][4096];
std::atomic<int> g_inflight_current{0};

void publish_inflight(const std::string& text) {
  const int next = 1 - g_inflight_current.load();
  const std::size_t n = std::min(text.size(), sizeof g_inflight[0] - 1);
  std::memcpy(g_inflight[next], text.data(), n);
  g_inflight[next][n] = '\0';
  g_inflight_current.store(next);
}

extern "C" void on_terminate(int sig) {
  const char* text = g_inflight[g_inflight_current.load()];
  const char head[] = "fingerforge: error: the MPI run was ended (a rank died or mpirun was stopped); ";
  const char tail[] = "; nothing of this batch was written\n";
  [[maybe_unused]] ssize_t w = ::write(2, head, sizeof head - 1);
  w = ::write(2, text, std::strlen(text));
  w = ::write(2, tail, sizeof tail - 1);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

// Ends every rank after rank 0 said why; its SIGTERM handler would only repeat it.
[[noreturn]] void abort_run() {
  std::fflush(stderr);
  std::signal(SIGTERM, SIG_DFL);
  MPI_Abort(MPI_COMM_WORLD, kExitRuntime);
  std::_Exit(kExitRuntime);
}

void send_bytes(const std::string& bytes, int dest, int tag) {
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD);
}

std::string receive_bytes(int source, int tag, int* from = nullptr) {
  MPI_Status st;
  MPI_Probe(source, tag, MPI_COMM_WORLD, &st);
  int n = 0;
  MPI_Get_count(&st, MPI_BYTE, &n);
  std::string bytes(static_cast<std::size_t>(n), '\0');
  MPI_Recv(bytes.data(), n, MPI_BYTE, st.MPI_SOURCE, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  if (from) *from = st.MPI_SOURCE;
  return bytes;
}

// Waits for a message without spinning a core: Open MPI's blocking receive polls at full speed,
// which on a machine with as many ranks as cores would take a core from the simulations. Each
// probe costs a pass through Open MPI's progress engine, so the pause between probes grows from
// 0.1 to 5 ms while nothing comes (measured: probing every 0.2 ms cost rank 0's simulations a
// sixth of their core; 5 ms keeps a worker's wait for its next chunk well under 1 % of a chunk).
bool wait_message(int source, int tag, double timeout_s, int* from) {
  const auto t0 = Clock::now();
  auto pause = std::chrono::microseconds(100);
  for (;;) {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(source, tag, MPI_COMM_WORLD, &flag, &st);
    if (flag) {
      if (from) *from = st.MPI_SOURCE;
      return true;
    }
    if (timeout_s > 0 && std::chrono::duration<double>(Clock::now() - t0).count() > timeout_s) return false;
    std::this_thread::sleep_for(pause);
    pause = std::min(pause * 2, std::chrono::microseconds(5000));
  }
}

// Grasps [b, e) of job on this rank's threads, into out[b, e).
void simulate_range(const BatchJob& job, std::size_t b, std::size_t e, std::vector<GraspRecord>& out) {
  BatchJob part = job;
  part.size = e - b;
  part.progress = {};
  part.simulate = [&job, b](std::size_t i) { return job.simulate(b + i); };
  std::vector<GraspRecord> recs = run_on_threads(part);
  for (std::size_t i = 0; i < recs.size(); ++i) out[b + i] = std::move(recs[i]);
}

std::string records_text(const std::vector<GraspRecord>& out, std::size_t begin, std::size_t end) {
  std::string s;
  for (std::size_t i = begin; i < end; ++i) s += std::to_string(i) + " " + record_to_json_line(out[i]) + "\n";
  return s;
}

// Parses "index record" lines into out; returns how many.
std::size_t read_records(const std::string& text, std::size_t first_line, std::vector<GraspRecord>& out, int from_rank) {
  std::istringstream in(text);
  std::string line;
  std::size_t k = 0, n = 0;
  while (std::getline(in, line)) {
    if (k++ < first_line) continue;
    const std::size_t sp = line.find(' ');
    const std::size_t i = std::stoul(line.substr(0, sp));
    if (i >= out.size()) throw ff::RuntimeError("rank " + std::to_string(from_rank) + " sent grasp " + std::to_string(i) + " of a batch of " + std::to_string(out.size()));
    out[i] = record_from_json_line(std::string_view(line).substr(sp + 1), "rank " + std::to_string(from_rank) + " grasp " + std::to_string(i));
    ++n;
  }
  return n;
}

class MpiBatchRunner final : public BatchRunner {
 public:
  MpiBatchRunner(int rank, int size) : rank_(rank), size_(size) {}
  double timeout_s = 1800;

  std::vector<GraspRecord> run(const BatchJob& job) override {
    ++batch_;
    std::vector<GraspRecord> out(job.size);
    if (rank_ == 0)
      manage(job, out);
    else
      work(job, out);
    share(out);
    return out;
  }

  bool agree(bool local) override {
    int v = local ? 1 : 0;
    MPI_Bcast(&v, 1, MPI_INT, 0, MPI_COMM_WORLD);
    return v != 0;
  }

 private:
  // The header of every request: which batch, what it computes, how many threads ask.
  std::string header(const BatchJob& job) const {
    char h[96];
    std::snprintf(h, sizeof h, "batch %ld fingerprint %016llx threads %d\n", batch_,
                  static_cast<unsigned long long>(job.fingerprint), threads_of(job));
    return h;
  }
  static int threads_of(const BatchJob& job) {
    return batch_threads(job.threads);
  }

  // Rank 0: hands out chunks on demand, simulates chunks itself on a second thread meanwhile.
  void manage(const BatchJob& job, std::vector<GraspRecord>& out) {
    std::mutex m;
    std::size_t next = 0, done = 0;
    // Guided self-scheduling: a third of an even share of what is left, at least the asker's
    // thread count, so chunks shrink towards the end of a batch and the last grasps spread out.
    auto take = [&](int threads) -> std::pair<std::size_t, std::size_t> {
      std::lock_guard lock(m);
      const std::size_t left = job.size - next;
      std::size_t n = std::max<std::size_t>(static_cast<std::size_t>(threads), left / (3 * static_cast<std::size_t>(size_)));
      n = std::min({n, left, static_cast<std::size_t>(8 * threads)});
      const std::size_t b = next;
      next += n;
      return {b, next};
    };
    auto count = [&](std::size_t n) {
      std::lock_guard lock(m);
      done += n;
      if (job.progress) job.progress(done);
    };
    std::vector<std::pair<std::size_t, std::size_t>> inflight(static_cast<std::size_t>(size_), {0, 0});
    // A rank that never asks is as stuck as one that never answers: its clock starts now.
    std::vector<Clock::time_point> sent(static_cast<std::size_t>(size_), Clock::now());
    std::vector<char> joined(static_cast<std::size_t>(size_), 0);
    std::mutex inflight_mutex;
    std::vector<int> owner(job.size, 0);  // which rank simulated each grasp
    auto publish = [&] {
      std::ostringstream os;
      os << "grasps in flight of batch " << batch_ << ":";
      bool any = false;
      for (int r = 0; r < size_; ++r) {
        const auto [b, e] = inflight[static_cast<std::size_t>(r)];
        if (e > b) os << " rank " << r << " [" << b << ", " << e << ")";
        any = any || e > b;
      }
      if (!any) os << " none";
      publish_inflight(os.str());
    };

    std::exception_ptr local_error;
    std::thread local([&] {
      try {
        for (;;) {
          const auto [b, e] = take(threads_of(job));
          if (b == e) break;
          {
            std::lock_guard lock(inflight_mutex);
            inflight[0] = {b, e};
            publish();
          }
          simulate_range(job, b, e, out);
          for (std::size_t i = b; i < e; ++i) owner[i] = 0;
          {
            std::lock_guard lock(inflight_mutex);
            inflight[0] = {0, 0};
            publish();
          }
          count(e - b);
        }
      } catch (...) {
        local_error = std::current_exception();
      }
    });

    const std::string mine = header(job);
    int active = size_ - 1;
    std::size_t messages = 0, bytes = 0;
    double busy_s = 0;
    while (active > 0) {
      int from = -1;
      if (!wait_message(MPI_ANY_SOURCE, kTagRequest, 1.0, &from)) {
        std::lock_guard lock(inflight_mutex);
        for (int r = 1; r < size_; ++r) {
          const auto [b, e] = inflight[static_cast<std::size_t>(r)];
          const double held = std::chrono::duration<double>(Clock::now() - sent[static_cast<std::size_t>(r)]).count();
          if (!joined[static_cast<std::size_t>(r)] && timeout_s > 0 && held > timeout_s) {
            std::fprintf(stderr,
                         "fingerforge: error: MPI rank %d has not asked for grasps of batch %ld %.0f s after rank 0 started it "
                         "(--mpi-timeout %.0f s): it hangs, or is still setting up; ending the run, nothing of this batch was "
                         "written\n",
                         r, batch_, held, timeout_s);
            abort_run();
          }
          if (e > b && timeout_s > 0 && held > timeout_s) {
            std::fprintf(stderr,
                         "fingerforge: error: MPI rank %d has not answered for %.0f s while simulating grasps [%zu, %zu) of "
                         "batch %ld (--mpi-timeout %.0f s); ending the run, nothing of this batch was written\n",
                         r, held, b, e, batch_, timeout_s);
            abort_run();
          }
        }
        continue;
      }
      const auto t0 = Clock::now();
      const std::string msg = receive_bytes(from, kTagRequest);
      ++messages;
      bytes += msg.size();
      const std::size_t eol = msg.find('\n');
      const std::string head = msg.substr(0, eol + 1);
      // "threads N" is the asker's own; the rest must match this rank's header exactly.
      auto strip_threads = [](const std::string& h) { return h.substr(0, h.find(" threads ")); };
      if (strip_threads(head) != strip_threads(mine)) {
        std::fprintf(stderr,
                     "fingerforge: error: MPI rank %d computes a different batch (%s) than rank 0 (%s): the ranks do not "
                     "see the same scenario, meshes, engine or build\n",
                     from, strip_threads(head).c_str(), strip_threads(mine).c_str());
        abort_run();
      }
      const int threads = std::atoi(head.c_str() + head.find(" threads ") + 9);
      const std::size_t got = read_records(msg, 1, out, from);
      if (got) {
        const auto [pb, pe] = inflight[static_cast<std::size_t>(from)];
        for (std::size_t i = pb; i < pe; ++i) owner[i] = from;
      }
      std::pair<std::size_t, std::size_t> chunk = take(std::max(1, threads));
      const std::int64_t range[2] = {static_cast<std::int64_t>(chunk.first), static_cast<std::int64_t>(chunk.second)};
      MPI_Send(range, 2, MPI_INT64_T, from, kTagWork, MPI_COMM_WORLD);
      ++messages;
      bytes += sizeof range;
      {
        std::lock_guard lock(inflight_mutex);
        inflight[static_cast<std::size_t>(from)] = chunk;
        joined[static_cast<std::size_t>(from)] = 1;
        sent[static_cast<std::size_t>(from)] = Clock::now();
        publish();
      }
      if (chunk.first == chunk.second) --active;
      busy_s += std::chrono::duration<double>(Clock::now() - t0).count();
      if (got) count(got);
    }
    local.join();
    if (local_error) std::rethrow_exception(local_error);
    // Who did what: grasps and simulated wall time per rank, and the slowest grasp (the floor
    // of a batch's time however many ranks share it).
    std::vector<std::size_t> n_by_rank(static_cast<std::size_t>(size_), 0);
    std::vector<double> ms_by_rank(static_cast<std::size_t>(size_), 0);
    double slowest_ms = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
      ++n_by_rank[static_cast<std::size_t>(owner[i])];
      ms_by_rank[static_cast<std::size_t>(owner[i])] += out[i].wall_ms;
      slowest_ms = std::max(slowest_ms, out[i].wall_ms);
    }
    std::ostringstream per_rank;
    for (int r = 0; r < size_; ++r)
      per_rank << (r ? ", " : "") << "rank " << r << " " << n_by_rank[static_cast<std::size_t>(r)] << " grasps "
               << static_cast<long>(ms_by_rank[static_cast<std::size_t>(r)]) << " ms";
    debug("mpi: batch " + std::to_string(batch_) + ": " + per_rank.str() + "; slowest grasp " +
          std::to_string(static_cast<long>(slowest_ms)) + " ms");
    char line[200];
    std::snprintf(line, sizeof line,
                  "mpi: batch %ld: %zu grasps on %d ranks, %zu messages, %zu bytes, manager busy %.0f us (%.1f us/grasp)",
                  batch_, job.size, size_, messages, bytes, busy_s * 1e6, job.size ? busy_s * 1e6 / double(job.size) : 0.0);
    debug(line);
  }

  // Ranks > 0: ask, simulate, send back with the next request, until the manager says done.
  void work(const BatchJob& job, std::vector<GraspRecord>& out) {
    std::string results;
    for (;;) {
      send_bytes(header(job) + results, 0, kTagRequest);
      wait_message(0, kTagWork, 0, nullptr);
      std::int64_t range[2];
      MPI_Recv(range, 2, MPI_INT64_T, 0, kTagWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      const auto b = static_cast<std::size_t>(range[0]), e = static_cast<std::size_t>(range[1]);
      if (b == e) return;
      simulate_range(job, b, e, out);
      results = records_text(out, b, e);
    }
  }

  // Every rank leaves with every record, so that what follows the batch (indices, the
  // optimizer's next step) is the same computation everywhere.
  void share(std::vector<GraspRecord>& out) {
    std::string text = rank_ == 0 ? records_text(out, 0, out.size()) : std::string();
    std::uint64_t n = text.size();
    MPI_Bcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
    text.resize(n);
    constexpr std::uint64_t kPiece = 1u << 30;
    for (std::uint64_t off = 0; off < n; off += kPiece)
      MPI_Bcast(text.data() + off, static_cast<int>(std::min(kPiece, n - off)), MPI_BYTE, 0, MPI_COMM_WORLD);
    if (rank_ != 0 && read_records(text, 0, out, 0) != out.size())
      throw ff::RuntimeError("MPI: rank 0 shared fewer records than the batch holds");
  }

  int rank_, size_;
  long batch_ = 0;
};

std::shared_ptr<MpiBatchRunner> g_runner;

}  // namespace

MpiScope::MpiScope(int& argc, char**& argv) {
  // Only when launched by mpirun: a plain start stays a plain single process.
  if (!std::getenv("OMPI_COMM_WORLD_SIZE") && !std::getenv("PMIX_RANK")) return;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  initialized_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  if (size_ < 2) return;
  g_runner = std::make_shared<MpiBatchRunner>(rank_, size_);
  set_batch_runner(g_runner);
  if (rank_ == 0) {
    publish_inflight("no grasps in flight");
    std::signal(SIGTERM, on_terminate);
    std::signal(SIGINT, on_terminate);
  } else {
    set_writes_outputs(false);
    if (!std::freopen("/dev/null", "w", stdout)) std::fprintf(stderr, "fingerforge rank %d: cannot silence stdout\n", rank_);
  }
}

void MpiScope::set_timeout_s(double s) {
  if (g_runner) g_runner->timeout_s = s;
}

void MpiScope::finalize() {
  if (initialized_ && !finalized_) {
    MPI_Finalize();
    finalized_ = true;
  }
}

MpiScope::~MpiScope() {
  // An error path leaves without MPI_Finalize on purpose: a rank that stops with an error makes
  // mpirun end the others, where a finalize would wait for ranks still inside a batch.
  set_batch_runner(nullptr);
}

}  // namespace ff::cli

#endif
