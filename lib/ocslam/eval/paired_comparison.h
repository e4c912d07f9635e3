#pragma once
// The paired comparison of two estimators A and B run on the same inputs (docs/statistics.md):
// per pair the difference d = b - a of a metric where lower is better (positive: A better; a
// failed run loses to one that did not fail, two failed runs tie), then the wins, losses and
// ties, the exact two-sided sign test, the Wilcoxon signed-rank test (exact or normal
// approximation), and the Hodges-Lehmann estimate of the shift with its distribution-free
// confidence interval. Used by ocslam-table --compare (docs/cli.md, docs/outputs.md).

#include <cstdint>
#include <vector>

namespace ocslam::eval {

/// One pair: the metric of A and of B on the same run, and whether each failed (a failed run's
/// metric is not read).
struct PairedSample {
  double a = 0, b = 0;
  bool failed_a = false, failed_b = false;
};

struct PairedComparison {
  int n = 0;                           ///< pairs
  int wins = 0, losses = 0, ties = 0;  ///< d > 0 (A better), d < 0, d == 0
  int failed_a = 0, failed_b = 0;      ///< runs where A (B) failed, alone or with the other
  double estimate = 0;             ///< Hodges-Lehmann: median of the Walsh averages (NaN: n = 0)
  double ci_low = 0, ci_high = 0;  ///< its interval (-inf, +inf when unbounded)
  double confidence = 0.95;        ///< the interval's level
  double sign_p = 1;               ///< exact two-sided sign test, ties dropped
  double wilcoxon_p = 1;           ///< two-sided signed-rank test, zeros dropped
  bool wilcoxon_exact = false;     ///< exact null distribution (else normal approximation)
};

/// The comparison of the pairs at `confidence` (strictly between 0 and 1). Throws
/// std::invalid_argument for a confidence outside (0, 1) or a metric of a run that did not fail
/// that is not a finite number.
PairedComparison comparePaired(const std::vector<PairedSample>& samples, double confidence = 0.95);

/// The null distribution of the signed-rank statistic for n nonzero differences without ties
/// (0 <= n <= 62): counts[t] = the number of subsets of {1..n} whose sum is t, t = 0..n(n+1)/2
/// (they add up to 2^n).
std::vector<std::uint64_t> signedRankCounts(int n);

/// The largest t with P(T <= t) <= alpha / 2 under signedRankCounts(n) (the lower critical
/// value of the two-sided test at level alpha), or -1 when even P(T <= 0) = 2^-n exceeds it.
int signedRankCriticalValue(int n, double alpha);

/// The standard normal quantile: P(Z <= normalQuantile(p)) = p, 0 < p < 1.
double normalQuantile(double p);

}  // namespace ocslam::eval
