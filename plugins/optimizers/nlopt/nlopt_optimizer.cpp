// nlopt: NLopt's derivative-free algorithms by name. Nelder–Mead (the paper's simplex) is the
// default. Bounds are the unit box; the budget is a number of evaluations (and optionally a
// wall time); the seed feeds NLopt's generator for the stochastic algorithms (crs2, isres,
// praxis), so a run is reproducible.
#include <nlopt.hpp>

#include <exception>
#include <map>
#include <stdexcept>

#include "fingerforge/sdk/optimizer.hpp"
#include "fingerforge/sdk/plugin.hpp"

namespace {

const std::vector<std::pair<std::string, nlopt::algorithm>>& table() {
  static const std::vector<std::pair<std::string, nlopt::algorithm>> t{
      {"nelder-mead", nlopt::LN_NELDERMEAD}, {"sbplx", nlopt::LN_SBPLX},   {"bobyqa", nlopt::LN_BOBYQA},
      {"cobyla", nlopt::LN_COBYLA},          {"praxis", nlopt::LN_PRAXIS}, {"crs2", nlopt::GN_CRS2_LM},
      {"isres", nlopt::GN_ISRES},            {"direct-l", nlopt::GN_DIRECT_L}};
  return t;
}

std::string describe(nlopt::result r) {
  switch (r) {
    case nlopt::MAXEVAL_REACHED: return "budget of evaluations reached";
    case nlopt::MAXTIME_REACHED: return "wall-time budget reached";
    case nlopt::XTOL_REACHED: return "x tolerance reached";
    case nlopt::FTOL_REACHED: return "f tolerance reached";
    case nlopt::STOPVAL_REACHED: return "target value reached";
    case nlopt::SUCCESS: return "converged";
    default: return "stopped (" + std::to_string(static_cast<int>(r)) + ")";
  }
}

class NloptOptimizer final : public ff::Optimizer {
 public:
  std::vector<std::string> algorithms() const override {
    std::vector<std::string> names;
    for (const auto& [n, a] : table()) names.push_back(n);
    return names;
  }

  ff::OptimizerResult maximize(const ff::OptimizerProblem& p) const override {
    nlopt::algorithm alg{};
    bool found = false;
    std::string known;
    for (const auto& [n, a] : table()) {
      known += (known.empty() ? "" : ", ") + n;
      if (n == p.algorithm) alg = a, found = true;
    }
    if (!found) throw std::invalid_argument("unknown NLopt algorithm '" + p.algorithm + "'; known: " + known);
    const unsigned n = static_cast<unsigned>(p.x0.size());
    ff::OptimizerResult res;
    res.x_best = p.x0;
    if (n == 0) {  // nothing to vary: one evaluation of the start
      res.f_best = p.objective(p.x0);
      res.evaluations = 1;
      res.stop_reason = "no free parameters";
      return res;
    }
    nlopt::srand(p.seed);
    nlopt::opt opt(alg, n);
    opt.set_lower_bounds(std::vector<double>(n, 0.0));
    opt.set_upper_bounds(std::vector<double>(n, 1.0));
    // NLopt's C++ wrapper turns exceptions from the objective into its own error codes; keep
    // the original, stop NLopt, and rethrow it after optimize() returns.
    struct Ctx {
      const ff::OptimizerProblem* p;
      nlopt::opt* opt;
      int evals;
      std::exception_ptr error;
    } ctx{&p, &opt, 0, nullptr};
    opt.set_max_objective(
        [](unsigned, const double* x, double*, void* data) -> double {
          auto* c = static_cast<Ctx*>(data);
          ++c->evals;
          try {
            return c->p->objective(std::vector<double>(x, x + c->p->x0.size()));
          } catch (...) {
            c->error = std::current_exception();
            c->opt->force_stop();
            return 0.0;
          }
        },
        &ctx);
    opt.set_maxeval(p.max_evaluations);
    if (p.max_time_s > 0) opt.set_maxtime(p.max_time_s);
    opt.set_xtol_abs(p.x_tolerance);
    if (alg != nlopt::GN_DIRECT_L && alg != nlopt::GN_CRS2_LM && alg != nlopt::GN_ISRES)
      opt.set_initial_step(std::vector<double>(n, p.initial_step));
    if (alg == nlopt::GN_ISRES || alg == nlopt::GN_CRS2_LM) opt.set_population(0);
    std::vector<double> x = p.x0;
    for (double& v : x) v = std::min(1.0, std::max(0.0, v));
    double f = 0;
    nlopt::result r;
    try {
      r = opt.optimize(x, f);
    } catch (const nlopt::roundoff_limited&) {
      r = nlopt::SUCCESS;  // converged as far as rounding allows; x and f hold the best point
      f = opt.last_optimum_value();
    } catch (const nlopt::forced_stop&) {
      if (ctx.error) std::rethrow_exception(ctx.error);
      throw;
    }
    if (ctx.error) std::rethrow_exception(ctx.error);
    res.x_best = x;
    res.f_best = f;
    res.evaluations = ctx.evals;
    res.stop_reason = describe(r);
    return res;
  }
};

const char* const kCaps[] = {"derivative-free", "bounded", "nelder-mead", "sbplx", "bobyqa", "cobyla", "praxis",
                             "crs2", "isres", "direct-l", nullptr};

}  // namespace

FINGERFORGE_PLUGIN(FF_PLUGIN_OPTIMIZER, "nlopt", "0.1.0", "NLopt derivative-free optimizers (Nelder-Mead default)",
                   NloptOptimizer, kCaps)
