#include "progress.hpp"

#include <unistd.h>

#include <cstdio>

#include "common.hpp"

namespace ff::cli {

Progress::Progress(std::string phase, std::size_t total)
    : phase_(std::move(phase)), total_(total), tty_(::isatty(2) == 1 && g_verbosity != Verbosity::Quiet),
      start_(std::chrono::steady_clock::now()), last_(start_) {
  if (!tty_) log(phase_ + ": " + std::to_string(total_) + " grasps");
}

Progress::~Progress() { finish(); }

void Progress::update(std::size_t done) {
  if (!tty_) return;
  std::lock_guard lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  if (done < total_ && now - last_ < std::chrono::milliseconds(200)) return;
  last_ = now;
  const double s = std::chrono::duration<double>(now - start_).count();
  const double rate = s > 0 ? done / s : 0;
  const double eta = rate > 0 ? (total_ - done) / rate : 0;
  std::fprintf(stderr, "\r%s: %zu/%zu grasps, %.1f/s, ETA %.0f s   ", phase_.c_str(), done, total_, rate, eta);
  std::fflush(stderr);
}

void Progress::finish() {
  std::lock_guard lock(mutex_);
  if (finished_) return;
  finished_ = true;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s: %zu grasps in %.1f s", phase_.c_str(), total_, s);
  if (tty_) std::fprintf(stderr, "\r%s%30s\n", buf, "");
  else log(buf);
}

}  // namespace ff::cli
