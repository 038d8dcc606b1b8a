// Progress on stderr: a live "done/total, rate, ETA" line when stderr is a terminal, one line
// per phase otherwise (logs and CI stay readable). Thread-safe: grasp workers call update().
#pragma once
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace ff::cli {

class Progress {
 public:
  Progress(std::string phase, std::size_t total);
  ~Progress();
  void update(std::size_t done);
  void finish();

 private:
  std::string phase_;
  std::size_t total_;
  bool tty_, finished_ = false;
  std::chrono::steady_clock::time_point start_, last_;
  std::mutex mutex_;
};

}  // namespace ff::cli
