// The statistics of a consistency study (eval/run_statistics.h) against hand-computed values and
// published chi-square table values.

#include "ocslam/eval/run_statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ocslam/core/chi_square.h"

using namespace ocslam;

TEST(RunStatistics, QuantilesInterpolateBetweenOrderStatistics) {
  const std::vector<double> v = {5, 1, 4, 2, 3, 10};  // sorted: 1 2 3 4 5 10
  EXPECT_DOUBLE_EQ(eval::quantile(v, 0.5), 3.5);      // h = 2.5
  EXPECT_DOUBLE_EQ(eval::quantile(v, 0.05), 1.25);    // h = 0.25
  EXPECT_DOUBLE_EQ(eval::quantile(v, 0.95), 8.75);    // h = 4.75: 5 + 0.75 (10 - 5)
  EXPECT_DOUBLE_EQ(eval::quantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(eval::quantile(v, 1.0), 10.0);
  EXPECT_DOUBLE_EQ(eval::quantile({7.0}, 0.3), 7.0);
  EXPECT_TRUE(std::isnan(eval::quantile({}, 0.5)));
  EXPECT_THROW(eval::quantile(v, 1.5), std::invalid_argument);
}

TEST(RunStatistics, OneDivergedRunMovesTheMeanButNotTheMedian) {
  // The FEJ-EKF's per-run pose NEES of a 10-run Table I study (seed 7): one run carries most of
  // the mean; the median stays where the other nine are.
  const std::vector<double> nees = {2.4, 2.8, 21.5, 104.2, 3.1, 3.7, 13.5, 2.2, 3.0, 1239.3};
  const eval::Distribution d = eval::distributionOf(nees);
  EXPECT_EQ(d.count, 10);
  EXPECT_NEAR(d.median, 3.4, 1e-12);  // (3.1 + 3.7) / 2
  EXPECT_DOUBLE_EQ(d.min, 2.2);
  EXPECT_DOUBLE_EQ(d.max, 1239.3);
  EXPECT_NEAR(d.p95, 104.2 + 0.55 * (1239.3 - 104.2), 1e-9);  // h = 8.55
}

TEST(RunStatistics, ChiSquareQuantilesMatchPublishedTables) {
  // Abramowitz and Stegun, Table 26.8 / any chi-square table, to the digits printed there.
  EXPECT_NEAR(core::chiSquareQuantile(0.025, 3), 0.216, 5e-4);
  EXPECT_NEAR(core::chiSquareQuantile(0.975, 3), 9.348, 5e-4);
  EXPECT_NEAR(core::chiSquareQuantile(0.9999, 3), 21.108, 5e-4);
  EXPECT_NEAR(core::chiSquareQuantile(0.99, 2), 9.210, 5e-4);
  EXPECT_NEAR(core::chiSquareQuantile(0.025, 30), 16.791, 5e-4);
  EXPECT_NEAR(core::chiSquareQuantile(0.975, 30), 46.979, 5e-4);
  EXPECT_NEAR(core::chiSquareQuantile(0.025, 100), 74.222, 5e-4);
  EXPECT_NEAR(core::chiSquareQuantile(0.975, 100), 129.561, 5e-4);
}

TEST(RunStatistics, AneesIntervalIsTheScaledChiSquareInterval) {
  // 10 runs of a 3-dof error: chi2(30) quantiles / 10.
  const eval::AneesInterval i = eval::aneesInterval(3, 10);
  EXPECT_NEAR(i.lo, 1.6791, 5e-5);
  EXPECT_NEAR(i.hi, 4.6979, 5e-5);
  const eval::AneesInterval single = eval::aneesInterval(3, 1);
  EXPECT_NEAR(single.lo, 0.216, 5e-4);
  EXPECT_NEAR(single.hi, 9.348, 5e-4);
  EXPECT_THROW(eval::aneesInterval(3, 0), std::invalid_argument);
}

TEST(RunStatistics, VerdictCountsTheStepsInsideTheInterval) {
  // 100 steps: 96 at 3 (inside [1.68, 4.70]), 4 at 20: 96 % inside -> consistent.
  std::vector<double> anees(100, 3.0);
  for (int k = 0; k < 4; ++k) anees[10 * k] = 20.0;
  eval::ConsistencyVerdict v = eval::aneesVerdict(anees, 3, 10);
  EXPECT_EQ(v.steps, 100);
  EXPECT_DOUBLE_EQ(v.inside_fraction, 0.96);
  EXPECT_TRUE(v.consistent);
  anees[55] = 0.5;  // below the interval: also outside
  anees[56] = 6.0;
  v = eval::aneesVerdict(anees, 3, 10);
  EXPECT_DOUBLE_EQ(v.inside_fraction, 0.94);
  EXPECT_FALSE(v.consistent);
  EXPECT_FALSE(eval::aneesVerdict({}, 3, 10).consistent);
  EXPECT_DOUBLE_EQ(eval::shareInsideChiSquareBand({0.1, 1.0, 5.0, 9.0, 10.0}, 3), 0.6);
}

TEST(RunStatistics, DivergenceNeedsMostOfTheFinalWindowAboveTheThreshold) {
  const eval::DivergenceRule rule;
  EXPECT_NEAR(rule.threshold(), 21.108, 5e-4);
  EXPECT_EQ(rule.window(1000), 50);  // 5 % of the steps
  EXPECT_EQ(rule.window(100), 10);   // at least 10
  EXPECT_EQ(rule.window(4), 4);      // a short run: all of it

  // A run that blows up at step 900 of 1000 and stays up: diverged.
  std::vector<double> nees(1000, 3.0);
  for (int k = 900; k < 1000; ++k) nees[k] = 500.0;
  EXPECT_TRUE(eval::hasDiverged(nees, rule));
  // Its error swings through zero at some steps of the final window: still diverged...
  for (int k = 950; k < 1000; k += 3) nees[k] = 1.0;  // 17 of the last 50 steps back inside
  EXPECT_TRUE(eval::hasDiverged(nees, rule));
  // ...but not once half of the final window is back inside the bound.
  for (int k = 950; k < 975; ++k) nees[k] = 1.0;  // 25 + 8 of 50 inside: 17 above
  EXPECT_FALSE(eval::hasDiverged(nees, rule));
  // A huge excursion in the middle that recovers: not diverged, though its mean is large.
  std::vector<double> recovered(1000, 3.0);
  for (int k = 100; k < 600; ++k) recovered[k] = 1e4;
  EXPECT_FALSE(eval::hasDiverged(recovered, rule));
  // The count is strict: 6 of a 10-step window just above the threshold diverge, 5 do not.
  std::vector<double> edge(200, 3.0);
  for (int k = 190; k < 196; ++k) edge[k] = rule.threshold() * (1 + 1e-9);
  EXPECT_TRUE(eval::hasDiverged(edge, rule));
  edge[195] = rule.threshold() * (1 - 1e-9);
  EXPECT_FALSE(eval::hasDiverged(edge, rule));
  EXPECT_FALSE(eval::hasDiverged({}, rule));
}
