// The optimizer plugin on analytic functions, the design space, the journal, and resuming a
// design run after it was stopped (with an analytic evaluator, so that the test is about the
// bookkeeping and not the physics; the CLI tests kill a real run).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "fingerforge/design.hpp"
#include "fingerforge/registry.hpp"
#include "test_support.hpp"

using namespace ff;

namespace {

PluginPtr<Optimizer> nlopt_plugin() { return Registry::global().create<Optimizer>("nlopt"); }

// A smooth bump with its maximum 1 at (0.3, 0.7).
double bump(const std::vector<double>& x) { return std::exp(-8 * (std::pow(x[0] - 0.3, 2) + std::pow(x[1] - 0.7, 2))); }

std::vector<ParamSpec> specs() {
  return {{"a", "mm", 2, 0, 10, false}, {"b", "deg", 45, 0, 90, false}, {"c", "", 1, 0, 1, true}};
}

// Q of a design = the bump at its normalized parameters.
JournalEntry analytic(const ParamValues& v) {
  JournalEntry e;
  e.params = v;
  e.Q = bump({v.at("a") / 10, v.at("b") / 90});
  e.indices = {{"S", e.Q}};
  return e;
}

// A design run into `journal` that is killed (an exception from the evaluator) after `n`
// evaluations of `analytic`.
void run_until_killed(const DesignSpace& space, const ParamValues& start, const Optimizer& opt, const DesignSettings& settings,
                      const std::filesystem::path& journal, int n) {
  struct Stop {};
  int done = 0;
  DesignEvaluator dying = [&](const ParamValues& v) {
    if (++done > n) throw Stop{};
    return analytic(v);
  };
  Journal j(journal, false);
  EXPECT_THROW(run_design(space, start, opt, settings, dying, j), Stop);
}

}  // namespace

TEST(NloptOptimizer, EveryAlgorithmFindsTheMaximumOfABump) {
  const auto opt = nlopt_plugin();
  for (const std::string& alg : opt->algorithms()) {
    OptimizerProblem p;
    p.x0 = {0.6, 0.4};
    p.objective = bump;
    p.algorithm = alg;
    p.max_evaluations = alg == "isres" || alg == "crs2" ? 3000 : 400;
    p.x_tolerance = 1e-5;
    const OptimizerResult r = opt->maximize(p);
    EXPECT_GT(r.f_best, 0.99) << alg;
    EXPECT_NEAR(r.x_best[0], 0.3, 0.05) << alg;
    EXPECT_NEAR(r.x_best[1], 0.7, 0.05) << alg;
    EXPECT_LE(r.evaluations, p.max_evaluations) << alg;
  }
  EXPECT_EQ(opt->algorithms().front(), "nelder-mead");
}

TEST(NloptOptimizer, UnknownAlgorithmAndObjectiveErrors) {
  const auto opt = nlopt_plugin();
  OptimizerProblem p;
  p.x0 = {0.5};
  p.objective = [](const std::vector<double>&) { return 0.0; };
  p.algorithm = "simplex";
  try {
    opt->maximize(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("nelder-mead"), std::string::npos);
  }
  p.algorithm = "nelder-mead";
  p.objective = [](const std::vector<double>&) -> double { throw std::runtime_error("engine exploded"); };
  EXPECT_THROW(opt->maximize(p), std::runtime_error);  // the objective's own exception, not NLopt's
}

TEST(NloptOptimizer, SameSeedSameRunForStochasticAlgorithms) {
  const auto opt = nlopt_plugin();
  for (const char* alg : {"crs2", "isres", "praxis"}) {
    OptimizerProblem p;
    p.x0 = {0.6, 0.4};
    p.objective = bump;
    p.algorithm = alg;
    p.max_evaluations = 200;
    p.seed = 42;
    const OptimizerResult a = opt->maximize(p), b = opt->maximize(p);
    EXPECT_EQ(a.x_best, b.x_best) << alg;
    EXPECT_EQ(a.f_best, b.f_best) << alg;
  }
}

TEST(DesignSpace, NormalizesFreeParametersOnly) {
  const DesignSpace s(specs());
  ASSERT_EQ(s.free.size(), 2u);
  const std::vector<double> x = s.to_unit({{"a", 5}, {"b", 9}, {"c", 1}});
  EXPECT_DOUBLE_EQ(x[0], 0.5);
  EXPECT_DOUBLE_EQ(x[1], 0.1);
  const ParamValues v = s.from_unit({0.25, 1.0});
  EXPECT_DOUBLE_EQ(v.at("a"), 2.5);
  EXPECT_DOUBLE_EQ(v.at("b"), 90);
  EXPECT_DOUBLE_EQ(v.at("c"), 1);  // fixed: its start
}

TEST(Journal, IgnoresATornLastLineAndRefusesGarbage) {
  test::TempDir dir;
  const auto f = dir / "journal.jsonl";
  {
    Journal j(f, false);
    JournalEntry e = analytic({{"a", 2}, {"b", 45}, {"c", 1}});
    e.x = {0.2, 0.5};
    j.append(e);
  }
  { std::ofstream(f, std::ios::app) << "{\"k\": 1, \"x\": [0.3"; }  // killed mid-write
  Journal j(f, true);
  ASSERT_EQ(j.entries().size(), 1u);
  EXPECT_NE(j.find({0.2, 0.5}), nullptr);
  test::write_text(f, "not json\n{\"k\":0}\n");
  EXPECT_THROW(Journal(f, true), InputError);
}

TEST(RunDesign, ImprovesAndResumesToTheSameResultAfterAStop) {
  test::TempDir dir;
  const auto opt = nlopt_plugin();
  const DesignSpace space(specs());
  DesignSettings settings;
  settings.budget = 40;
  const ParamValues start{{"a", 6}, {"b", 36}};

  Journal full(dir / "full.jsonl", false);
  const DesignResult whole = run_design(space, start, *opt, settings, analytic, full);
  EXPECT_GT(whole.best.Q, whole.start.Q + 0.1);
  EXPECT_EQ(whole.evaluations, 40);

  // Stop after 17 evaluations (as a kill would), then resume from the journal.
  run_until_killed(space, start, *opt, settings, dir / "part.jsonl", 17);
  int fresh = 0;
  DesignEvaluator counting = [&](const ParamValues& v) {
    ++fresh;
    return analytic(v);
  };
  Journal j(dir / "part.jsonl", true);
  EXPECT_EQ(j.entries().size(), 17u);
  const DesignResult resumed = run_design(space, start, *opt, settings, counting, j);
  EXPECT_EQ(resumed.replayed, 17);
  EXPECT_EQ(fresh, 40 - 17);  // no journaled evaluation repeated
  EXPECT_EQ(resumed.best.x, whole.best.x);
  EXPECT_EQ(resumed.best.Q, whole.best.Q);
  EXPECT_EQ(resumed.evaluations, whole.evaluations);
}

// A strategy of two phases ("direct-l+nelder-mead"): the global search spends half the budget,
// then Nelder–Mead starts from the best design it found, with its first simplex initial_step
// away along each axis; killed in the second phase and resumed, it ends exactly as the whole run.
TEST(RunDesign, TwoPhasesHandTheBestOnAndResumeExactly) {
  test::TempDir dir;
  const auto opt = nlopt_plugin();
  const DesignSpace space(specs());
  DesignSettings settings;
  settings.budget = 40;
  settings.algorithm = "direct-l+nelder-mead";
  settings.initial_step = 0.05;
  const ParamValues start{{"a", 6}, {"b", 36}};
  Journal full(dir / "full.jsonl", false);
  const DesignResult whole = run_design(space, start, *opt, settings, analytic, full);
  ASSERT_EQ(whole.evaluations, 40);
  const auto& e = full.entries();
  const JournalEntry* best_first = &e[0];
  for (int k = 0; k < 20; ++k)
    if (e[k].score > best_first->score) best_first = &e[k];
  // the second phase's first new point: the best of the first, one axis moved by the step
  int moved = 0;
  for (std::size_t i = 0; i < e[20].x.size(); ++i) {
    const double d = std::abs(e[20].x[i] - best_first->x[i]);
    if (d > 1e-12) {
      ++moved;
      EXPECT_NEAR(d, 0.05, 1e-12);
    }
  }
  EXPECT_EQ(moved, 1);
  EXPECT_GE(whole.best.score, best_first->score);
  EXPECT_GT(whole.best.Q, whole.start.Q + 0.1);

  run_until_killed(space, start, *opt, settings, dir / "part.jsonl", 27);
  Journal j(dir / "part.jsonl", true);
  const DesignResult resumed = run_design(space, start, *opt, settings, analytic, j);
  EXPECT_EQ(resumed.best.x, whole.best.x);
  EXPECT_EQ(resumed.best.Q, whole.best.Q);
  ASSERT_EQ(j.entries().size(), e.size());
  for (std::size_t k = 0; k < e.size(); ++k) EXPECT_EQ(j.entries()[k].x, e[k].x) << k;
  settings.algorithm = "direct-l+sbplx+nelder-mead";
  Journal three(dir / "three.jsonl", false);
  EXPECT_THROW(run_design(space, start, *opt, settings, analytic, three), InputError);
}
