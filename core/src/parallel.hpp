// Core's one way of running independent jobs on several threads (private to core). Every
// batch — grasps, wrench hulls — honours the same `threads` option and leaves its results in
// slots by index, so what it computes never depends on how many threads did it.
#pragma once
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>

#include <cstddef>

#include "fingerforge/batch_runner.hpp"

namespace ff {

/// Calls job(i) for i in [0, n) on `threads` threads (0: all cores).
template <class Job>
void parallel_for_index(std::size_t n, int threads, Job&& job) {
  const int t = batch_threads(threads);
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(t));
  tbb::parallel_for(std::size_t{0}, n, job);
}

}  // namespace ff
