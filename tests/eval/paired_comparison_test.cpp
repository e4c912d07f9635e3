// The paired comparison of two estimators (eval/paired_comparison.h, docs/statistics.md)
// against hand-computed values and the published critical values of the Wilcoxon signed-rank
// test.

#include "ocslam/eval/paired_comparison.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

using namespace ocslam;
using eval::PairedSample;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Pairs with a = 0 and b = d: the differences b - a are exactly `d`.
std::vector<PairedSample> differences(const std::vector<double>& d) {
  std::vector<PairedSample> s;
  for (double v : d) s.push_back({0.0, v, false, false});
  return s;
}

}  // namespace

TEST(PairedComparison, FiveWinsGiveTheExactPValuesTwoOverThirtyTwo) {
  const auto r = eval::comparePaired(differences({0.5, 1.5, 2.5, 3.5, 4.5}));
  EXPECT_EQ(r.n, 5);
  EXPECT_EQ(r.wins, 5);
  EXPECT_EQ(r.losses, 0);
  EXPECT_EQ(r.ties, 0);
  EXPECT_TRUE(r.wilcoxon_exact);
  EXPECT_NEAR(r.sign_p, 2.0 / 32, 1e-15);      // 2 P(X <= 0), X ~ Bin(5, 1/2)
  EXPECT_NEAR(r.wilcoxon_p, 2.0 / 32, 1e-15);  // T+ = 15: only the full set reaches it
}

TEST(PairedComparison, SixWinsGiveTwoOverSixtyFour) {
  const auto r = eval::comparePaired(differences({1, 2, 3, 4, 5, 6}));
  EXPECT_TRUE(r.wilcoxon_exact);
  EXPECT_NEAR(r.sign_p, 2.0 / 64, 1e-15);
  EXPECT_NEAR(r.wilcoxon_p, 2.0 / 64, 1e-15);
}

TEST(PairedComparison, ThreePairsWithOneLossMatchTheEnumeratedDistribution) {
  // d = {1, -2, 3}: ranks 1, 2, 3, T+ = 4. Subset sums of {1,2,3}: 0 1 2 3 3 4 5 6, so
  // P(T >= 4) = 3/8 and p = 6/8. Sign test: 2 (C(3,0) + C(3,1)) / 8 = 1.
  const auto r = eval::comparePaired(differences({1, -2, 3}));
  EXPECT_EQ(r.wins, 2);
  EXPECT_EQ(r.losses, 1);
  EXPECT_TRUE(r.wilcoxon_exact);
  EXPECT_NEAR(r.wilcoxon_p, 0.75, 1e-15);
  EXPECT_DOUBLE_EQ(r.sign_p, 1.0);
}

TEST(PairedComparison, SignTestDropsTiesAndSumsTheBinomialTail) {
  // 7 wins, 2 losses, 3 ties: m = 9, 2 (1 + 9 + 36) / 512 = 92 / 512.
  const auto r = eval::comparePaired(differences({1, 2, 3, 4, 5, 6, 7, -8, -9, 0, 0, 0}));
  EXPECT_EQ(r.ties, 3);
  EXPECT_NEAR(r.sign_p, 92.0 / 512, 1e-14);
}

TEST(PairedComparison, AZeroDifferenceForcesTheNormalApproximation) {
  // d = {0, 1, 2, 3, 4}: m' = 4, T+ = 10, mean 5, var 4*5*9/24 = 7.5,
  // z = (10 - 5 - 0.5) / sqrt(7.5), p = erfc(z / sqrt 2).
  const auto r = eval::comparePaired(differences({0, 1, 2, 3, 4}));
  EXPECT_FALSE(r.wilcoxon_exact);
  EXPECT_NEAR(r.wilcoxon_p, 0.10034824646229079, 1e-12);
}

TEST(PairedComparison, TiedMagnitudesUseAverageRanksAndTheTieCorrection) {
  // |d| = 1 1 2 3 3 3: ranks 1.5 1.5 3 5 5 5, T+ = 18 (all but -2). mean 10.5,
  // var = 6*7*13/24 - (2^3 - 2)/48 - (3^3 - 3)/48 = 22.125, z = 7 / sqrt(22.125).
  const auto r = eval::comparePaired(differences({1, 1, -2, 3, 3, 3}));
  EXPECT_FALSE(r.wilcoxon_exact);
  EXPECT_NEAR(r.wilcoxon_p, 0.13670258397144947, 1e-12);
}

TEST(PairedComparison, MoreThanFiftyDifferencesUseTheNormalApproximation) {
  std::vector<double> d;
  for (int i = 1; i <= 51; ++i) d.push_back(i);
  EXPECT_FALSE(eval::comparePaired(differences(d)).wilcoxon_exact);
  d.pop_back();
  EXPECT_TRUE(eval::comparePaired(differences(d)).wilcoxon_exact);
}

TEST(PairedComparison, ExactCriticalValuesMatchThePublishedTable) {
  // Lower-tail critical values of the two-sided 0.05 signed-rank test (e.g. Wilcoxon, Katti
  // and Wilcox, 1963; every textbook table): the largest t with P(T <= t) <= 0.025.
  const std::vector<std::pair<int, int>> table = {{6, 0},   {7, 2},   {8, 3},   {9, 5},   {10, 8},
                                                  {15, 25}, {20, 52}, {25, 89}, {30, 137}};
  for (const auto& [n, t] : table) EXPECT_EQ(eval::signedRankCriticalValue(n, 0.05), t) << n;
  EXPECT_EQ(eval::signedRankCriticalValue(5, 0.05), -1);  // 2^-5 > 0.025: no critical value
}

TEST(PairedComparison, SignedRankCountsAreSymmetricAndAddUpToTwoToTheN) {
  for (int n : {0, 1, 4, 20, 50}) {
    const std::vector<std::uint64_t> c = eval::signedRankCounts(n);
    ASSERT_EQ(c.size(), static_cast<std::size_t>(n * (n + 1) / 2 + 1));
    std::uint64_t total = 0;
    for (std::size_t s = 0; s < c.size(); ++s) {
      total += c[s];
      EXPECT_EQ(c[s], c[c.size() - 1 - s]);
    }
    EXPECT_EQ(total, std::uint64_t{1} << n);
  }
  EXPECT_EQ(eval::signedRankCounts(4),
            (std::vector<std::uint64_t>{1, 1, 1, 2, 2, 2, 2, 2, 1, 1, 1}));
}

TEST(PairedComparison, ExactPValueCrossesFivePercentAtTheCriticalValue) {
  // n = 10, positive ranks {1, 7}: T+ = 8, the critical value, so p <= 0.05; {2, 7}: T+ = 9.
  std::vector<double> d8, d9;
  for (int i = 1; i <= 10; ++i) {
    d8.push_back(i == 1 || i == 7 ? i : -i);
    d9.push_back(i == 2 || i == 7 ? i : -i);
  }
  EXPECT_LE(eval::comparePaired(differences(d8)).wilcoxon_p, 0.05);
  EXPECT_GT(eval::comparePaired(differences(d9)).wilcoxon_p, 0.05);
}

TEST(PairedComparison, HodgesLehmannIsTheMedianOfTheWalshAverages) {
  // Walsh averages of {1, 2, 3}: 1 1.5 2 2 2.5 3, median 2. n = 3 is too few for a 95 %
  // interval (P(T <= 0) = 1/8 > 0.025): it is unbounded.
  const auto r = eval::comparePaired(differences({3, 1, 2}));
  EXPECT_DOUBLE_EQ(r.estimate, 2.0);
  EXPECT_EQ(r.ci_low, -kInf);
  EXPECT_EQ(r.ci_high, kInf);
  // {1, 2}: 1 1.5 2. {1, 2, 3, 10}: ten averages, 1 1.5 2 2 2.5 3 5.5 6 6.5 10, so the mean
  // of the middle two, (2.5 + 3) / 2.
  EXPECT_DOUBLE_EQ(eval::comparePaired(differences({1, 2})).estimate, 1.5);
  EXPECT_DOUBLE_EQ(eval::comparePaired(differences({1, 2, 3, 10})).estimate, 2.75);
}

TEST(PairedComparison, HodgesLehmannIntervalUsesTheExactCriticalValue) {
  // d = 1..10: C = 1 + 8 = 9. The Walsh sums i + j (i <= j) counted from below: 2:1 3:1 4:2
  // 5:2 6:3, so W_(9) = 6/2 = 3 and, by symmetry, W_(47) = 8; the median W_(28) = 11/2.
  std::vector<double> d;
  for (int i = 10; i >= 1; --i) d.push_back(i);
  const auto r = eval::comparePaired(differences(d));
  EXPECT_DOUBLE_EQ(r.estimate, 5.5);
  EXPECT_DOUBLE_EQ(r.ci_low, 3.0);
  EXPECT_DOUBLE_EQ(r.ci_high, 8.0);
  EXPECT_DOUBLE_EQ(r.confidence, 0.95);
  // A lower confidence narrows it: alpha = 0.5, the largest t with P(T <= t) <= 0.25 is 20.
  EXPECT_EQ(eval::signedRankCriticalValue(10, 0.5), 20);
  const auto narrow = eval::comparePaired(differences(d), 0.5);
  EXPECT_GT(narrow.ci_low, r.ci_low);
  EXPECT_LT(narrow.ci_high, r.ci_high);
}

TEST(PairedComparison, HodgesLehmannIntervalOfManyPairsUsesTheNormalQuantile) {
  // n = 60: C = floor(915 - 1.959963984540054 sqrt(18452.5)) = floor(648.76) = 648.
  std::vector<double> d;
  for (int i = 1; i <= 60; ++i) d.push_back(i * 0.25);
  std::vector<double> walsh;  // every (d_i + d_j) / 2, i <= j, sorted
  for (std::size_t i = 0; i < d.size(); ++i)
    for (std::size_t j = i; j < d.size(); ++j) walsh.push_back((d[i] + d[j]) / 2);
  std::sort(walsh.begin(), walsh.end());
  const auto r = eval::comparePaired(differences(d));
  EXPECT_EQ(walsh.size(), 1830u);
  EXPECT_DOUBLE_EQ(r.ci_low, walsh[648 - 1]);
  EXPECT_DOUBLE_EQ(r.ci_high, walsh[1830 - 648]);
  EXPECT_NEAR(eval::normalQuantile(0.975), 1.959963984540054, 1e-12);
  EXPECT_NEAR(eval::normalQuantile(0.5), 0.0, 1e-15);
}

TEST(PairedComparison, FailedRunsLoseToRunsThatDidNotFailAndTwoFailuresTie) {
  // d = {1, -inf (A failed), +inf (B failed), 0 (both failed), 0}.
  const std::vector<PairedSample> s = {{1, 2, false, false},
                                       {0, 5, true, false},
                                       {5, 0, false, true},
                                       {7, 7, true, true},
                                       {3, 3, false, false}};
  const auto r = eval::comparePaired(s);
  EXPECT_EQ(r.n, 5);
  EXPECT_EQ(r.wins, 2);
  EXPECT_EQ(r.losses, 1);
  EXPECT_EQ(r.ties, 2);
  EXPECT_EQ(r.failed_a, 2);
  EXPECT_EQ(r.failed_b, 2);
  // |d| = 1, inf, inf: ranks 1, 2.5, 2.5; T+ = 3.5, mean 3, var 3.5 - 6/48; the continuity
  // correction takes the 0.5 away: z = 0, p = 1.
  EXPECT_FALSE(r.wilcoxon_exact);
  EXPECT_DOUBLE_EQ(r.wilcoxon_p, 1.0);
  EXPECT_DOUBLE_EQ(r.sign_p, 1.0);
  // Walsh averages: -inf x4, 0 x4 (one of them -inf with +inf), 0.5 x2, 1, +inf x4: median 0.
  EXPECT_DOUBLE_EQ(r.estimate, 0.0);
}

TEST(PairedComparison, AnEstimatorThatAlwaysFailsHasAnInfiniteLoss) {
  const std::vector<PairedSample> s(4, {1, 2, true, false});
  const auto r = eval::comparePaired(s);
  EXPECT_EQ(r.losses, 4);
  EXPECT_EQ(r.failed_a, 4);
  EXPECT_EQ(r.estimate, -kInf);
  EXPECT_EQ(r.ci_low, -kInf);
}

TEST(PairedComparison, SwappingAAndBNegatesTheShiftAndKeepsThePValues) {
  const std::vector<double> a = {1.0, 2.5, 0.3, 4.0, 2.2, 1.1, 0.9, 3.3, 2.0, 1.7, 0.4, 2.8};
  const std::vector<double> b = {1.4, 2.1, 0.9, 4.0, 2.9, 1.8, 1.5, 3.0, 2.6, 1.7, 1.2, 3.9};
  for (bool with_failures : {false, true}) {
    std::vector<PairedSample> ab, ba;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const bool fa = with_failures && i == 2, fb = with_failures && (i == 5 || i == 2);
      ab.push_back({a[i], b[i], fa, fb});
      ba.push_back({b[i], a[i], fb, fa});
    }
    const auto x = eval::comparePaired(ab), y = eval::comparePaired(ba);
    EXPECT_EQ(x.wins, y.losses);
    EXPECT_EQ(x.losses, y.wins);
    EXPECT_EQ(x.ties, y.ties);
    EXPECT_EQ(x.failed_a, y.failed_b);
    EXPECT_GT(x.wins, x.losses);  // B is mostly worse here: A wins
    EXPECT_DOUBLE_EQ(x.estimate, -y.estimate);
    EXPECT_DOUBLE_EQ(x.ci_low, -y.ci_high);
    EXPECT_DOUBLE_EQ(x.ci_high, -y.ci_low);
    EXPECT_DOUBLE_EQ(x.sign_p, y.sign_p);
    EXPECT_DOUBLE_EQ(x.wilcoxon_p, y.wilcoxon_p);
    EXPECT_EQ(x.wilcoxon_exact, y.wilcoxon_exact);
  }
}

TEST(PairedComparison, NoPairsGiveNoEstimateAndPValuesOfOne) {
  const auto r = eval::comparePaired({});
  EXPECT_EQ(r.n, 0);
  EXPECT_TRUE(std::isnan(r.estimate));
  EXPECT_EQ(r.ci_low, -kInf);
  EXPECT_EQ(r.ci_high, kInf);
  EXPECT_DOUBLE_EQ(r.sign_p, 1.0);
  EXPECT_DOUBLE_EQ(r.wilcoxon_p, 1.0);
}

TEST(PairedComparison, RefusesABadConfidenceAndANonFiniteMetric) {
  EXPECT_THROW(eval::comparePaired(differences({1}), 1.0), std::invalid_argument);
  EXPECT_THROW(eval::comparePaired(differences({1}), 0.0), std::invalid_argument);
  EXPECT_THROW(eval::comparePaired(differences({std::nan("")})), std::invalid_argument);
  // A failed run's metric is not read.
  EXPECT_NO_THROW(eval::comparePaired({{std::nan(""), 1, true, false}}));
}
