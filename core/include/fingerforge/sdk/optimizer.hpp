// The optimizer plugin interface (C++17). An optimizer maximizes a function over the unit
// box [0, 1]^n: core normalizes every free finger parameter into it, so optimizers never see
// units or bounds. The objective is the quality Q of the design at x (0 for a refused one).
//
// Part of the plugin SDK. FF_SDK_OPTIMIZER_VERSION is the version of this interface; the loader
// refuses an optimizer plugin built against another one, and tests/unit/sdk_digest_test.cpp
// fails when this header changes without it.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "fingerforge/sdk/plugin.hpp"

#define FF_SDK_OPTIMIZER_VERSION 1u

namespace ff {

struct OptimizerProblem {
  std::vector<double> x0;                 ///< start, in [0, 1]^n
  std::function<double(const std::vector<double>&)> objective;  ///< Q(x), to maximize
  std::string algorithm;                  ///< one of the plugin's algorithms()
  int max_evaluations = 60;
  double max_time_s = 0;                  ///< 0: no wall-time limit (a limit makes runs depend on speed)
  double x_tolerance = 1e-3;              ///< stop when steps in the unit box get smaller than this
  double initial_step = 0.1;              ///< initial simplex / trust-region size in the unit box
  std::uint64_t seed = 1;                 ///< for stochastic algorithms
};

struct OptimizerResult {
  std::vector<double> x_best;
  double f_best = 0;
  int evaluations = 0;
  std::string stop_reason;  ///< e.g. "budget of evaluations reached", "x tolerance reached"
};

class Optimizer {
 public:
  virtual ~Optimizer() = default;
  /// Algorithm names this plugin offers, the default first.
  virtual std::vector<std::string> algorithms() const = 0;
  /// Maximizes; throws std::invalid_argument for an unknown algorithm (listing the known ones).
  /// Exceptions thrown by the objective propagate.
  virtual OptimizerResult maximize(const OptimizerProblem& problem) const = 0;
};

template <>
struct InterfaceVersion<FF_PLUGIN_OPTIMIZER> {
  static constexpr std::uint32_t value = FF_SDK_OPTIMIZER_VERSION;
};

}  // namespace ff
