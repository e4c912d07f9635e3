// The stop rules of the smoother's Gauss-Newton (batch/isam_stop_rules.h) on a toy 1-D
// least-squares problem, min 0.5 r(x)^2, iterated as x <- x - r(x) / slope: slope = r'(x) is
// Gauss-Newton, any other slope a chord iteration, which contracts linearly by
// |1 - r'(x*) / slope| (or oscillates, or diverges). Each rule is triggered deliberately.

#include "ocslam/batch/isam_stop_rules.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "ocslam/batch/isam_like_options.h"

namespace ocslam {
namespace {

using batch::GaussNewtonStopRules;
using batch::StopRuleOptions;
using batch::StopVerdict;

struct ToyRun {
  StopVerdict verdict;   ///< the rules that held at the last iteration
  int iterations = 0;    ///< accepted iterations
  bool rose = false;     ///< stopped because the rules rejected a risen cost
  double x = 0.0;        ///< the estimate at the end (the last step applied)
  double last_cost = 0;  ///< the last cost seen
};

ToyRun runToy(const std::function<double(double)>& r, double slope, double x0,
              const StopRuleOptions& options, int max_iterations = 100) {
  GaussNewtonStopRules rules(options);
  ToyRun run;
  run.x = x0;
  for (int it = 0; it < max_iterations; ++it) {
    const double residual = r(run.x);
    const double cost = 0.5 * residual * residual;
    const double step = -residual / slope;
    run.last_cost = cost;
    if (!rules.accepts(cost)) {
      run.rose = true;
      return run;
    }
    ++run.iterations;
    run.verdict = rules.accept(cost, std::abs(step));
    run.x += step;
    if (run.verdict.stop()) return run;
  }
  return run;
}

double linear(double x) { return x - 3.0; }

TEST(IsamStopRules, OneStepBelowTheToleranceStopsAtOnce) {
  // Rule 1 alone: the first step is 1e-12, below step_tolerance; no last step to contract from.
  const ToyRun run = runToy(linear, 1.0, 3.0 + 1e-12, StopRuleOptions{});
  EXPECT_EQ(run.iterations, 1);
  EXPECT_TRUE(run.verdict.small_step);
  EXPECT_FALSE(run.verdict.stalled);
  EXPECT_FALSE(run.verdict.accurate);
  EXPECT_FALSE(run.verdict.at_floor);
}

TEST(IsamStopRules, LinearContractionStopsWithinTheAccuracyOfTheOptimum) {
  // Rule 3 alone: a chord iteration on r = exp(x) - 2 with slope 3 contracts by 1/3 per step;
  // it stops once rho / (1 - rho) |step| <= 1e-7, long before a step is below 1e-10.
  const auto r = [](double x) { return std::exp(x) - 2.0; };
  StopRuleOptions options;
  const ToyRun run = runToy(r, 3.0, 0.0, options);
  EXPECT_TRUE(run.verdict.accurate);
  EXPECT_FALSE(run.verdict.small_step);
  EXPECT_FALSE(run.verdict.stalled);
  EXPECT_FALSE(run.verdict.at_floor);
  EXPECT_LE(std::abs(run.x - std::log(2.0)), 2.0 * options.accuracy);
  EXPECT_GT(std::abs(run.x - std::log(2.0)), 1e-12);  // not iterated to rounding

  // accuracy = 0: never by this rule; the same iteration runs on to rule 1.
  options.accuracy = 0.0;
  const ToyRun longer = runToy(r, 3.0, 0.0, options);
  EXPECT_TRUE(longer.verdict.small_step);
  EXPECT_FALSE(longer.verdict.accurate);
  EXPECT_GT(longer.iterations, run.iterations);
  EXPECT_LE(std::abs(longer.x - std::log(2.0)), 1e-10);
}

TEST(IsamStopRules, ACostThatNoLongerFallsAfterASmallStepHasStalled) {
  // Rule 2 alone: slope 1/2 overshoots to the mirror point, 3 + e -> 3 - e (e = 2^-23, exact),
  // so the cost stays the same after steps of 2.4e-7 <= stall_step.
  const ToyRun run = runToy(linear, 0.5, 3.0 + std::ldexp(1.0, -23), StopRuleOptions{});
  EXPECT_EQ(run.iterations, 2);
  EXPECT_TRUE(run.verdict.stalled);
  EXPECT_FALSE(run.verdict.small_step);
  EXPECT_FALSE(run.verdict.accurate);
  EXPECT_FALSE(run.verdict.at_floor);
}

TEST(IsamStopRules, TwoNonContractingStepsAtAFlatCostAreTheFloor) {
  // Rule 4 alone: the same oscillation with steps of 2e-3 (> stall_step): rho = 1 and the cost
  // unchanged at iterations 2 and 3, so it stops at 3.
  const ToyRun run = runToy(linear, 0.5, 3.0 + std::ldexp(1.0, -10), StopRuleOptions{});
  EXPECT_EQ(run.iterations, 3);
  EXPECT_TRUE(run.verdict.at_floor);
  EXPECT_FALSE(run.verdict.stalled);
  EXPECT_FALSE(run.verdict.small_step);
  EXPECT_FALSE(run.verdict.accurate);
}

TEST(IsamStopRules, ARisenCostIsRejectedAndARestartForgetsTheLastStep) {
  // Slope 1/4 triples the error each step: the second cost is 9 times the first.
  const ToyRun run = runToy(linear, 0.25, 4.0, StopRuleOptions{});
  EXPECT_TRUE(run.rose);
  EXPECT_EQ(run.iterations, 1);
  GaussNewtonStopRules rules{StopRuleOptions{}};
  EXPECT_TRUE(rules.accepts(1.0));  // anything after no iteration
  rules.accept(1.0, 0.1);
  EXPECT_EQ(rules.lastStep(), 0.1);
  EXPECT_TRUE(rules.accepts(1.0 + 0.5 * GaussNewtonStopRules::kCostRise));  // rounding
  EXPECT_FALSE(rules.accepts(1.0 + 2.0 * GaussNewtonStopRules::kCostRise));
  rules.restart(0.5);
  EXPECT_TRUE(std::isinf(rules.lastStep()));
  EXPECT_FALSE(rules.accepts(1.0));
  EXPECT_TRUE(rules.accepts(0.5));
}

TEST(IsamStopRules, TheTolerancesAreTheSmoothersOptions) {
  batch::IsamLikeOptions isam;
  isam.step_tolerance = 1.0;
  isam.stall_step = 2.0;
  isam.accuracy = 3.0;
  isam.cost_floor = 4.0;
  const StopRuleOptions rules = batch::stopRuleOptions(isam);
  EXPECT_EQ(rules.step_tolerance, 1.0);
  EXPECT_EQ(rules.stall_step, 2.0);
  EXPECT_EQ(rules.accuracy, 3.0);
  EXPECT_EQ(rules.cost_floor, 4.0);
}

}  // namespace
}  // namespace ocslam
