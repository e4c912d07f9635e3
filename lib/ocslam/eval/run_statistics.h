#pragma once
// Statistics of a consistency study beyond the mean (docs/simulation.md, "Statistics of a
// study"): quantiles over runs, the divergence rule, and the ANEES acceptance test of
// Bar-Shalom, Li and Kirubarajan (Estimation with Applications, 2001, Sec. 5.4).

#include <vector>

namespace ocslam::eval {

/// The p-quantile of `values` (0 <= p <= 1) by linear interpolation between order statistics
/// (Hyndman and Fan's definition 7, numpy's default): with the sorted values v_0..v_{n-1},
/// h = p (n - 1) and q = v_floor(h) + (h - floor(h)) (v_floor(h)+1 - v_floor(h)). NaN for an
/// empty set.
double quantile(std::vector<double> values, double p);

/// Median, 5 % and 95 % quantiles, minimum and maximum of a set of per-run values.
struct Distribution {
  int count = 0;
  double median = 0, p05 = 0, p95 = 0, min = 0, max = 0;
};
Distribution distributionOf(const std::vector<double>& values);

/// When a run counts as diverged: its robot-pose NEES lies above the chi-square(dof)
/// `probability` quantile at more than `share_above` of the last `window` scored steps, with
/// window = max(min_window, ceil(window_fraction * steps)). A consistent estimator exceeds that
/// quantile at one step with probability 1 - probability (1e-4), so a final window mostly above
/// it means the covariance no longer bounds the error and the run ended without recovering.
/// (Not "every step": on a loop the error of a diverged run swings through zero now and then.)
struct DivergenceRule {
  double probability = 0.9999;
  double dof = 3.0;
  double window_fraction = 0.05;
  int min_window = 10;
  double share_above = 0.5;
  /// The NEES threshold chi2_probability(dof) (21.108 for the defaults).
  double threshold() const;
  /// The window for a run of `steps` scored steps (all of them when the run is shorter).
  int window(int steps) const;
};

/// True when `pose_nees` (one value per scored step, in step order) meets the rule. A run with
/// no scored step has not diverged.
bool hasDiverged(const std::vector<double>& pose_nees, const DivergenceRule& rule = {});

/// The two-sided `confidence` acceptance interval of the average NEES over `runs` runs of a
/// dof-dimensional error: [chi2_{(1-c)/2}(dof runs) / runs, chi2_{(1+c)/2}(dof runs) / runs].
struct AneesInterval {
  double lo = 0, hi = 0;
};
AneesInterval aneesInterval(double dof, int runs, double confidence = 0.95);

/// The consistency verdict of a study from its per-step average NEES: the share of steps whose
/// ANEES lies inside the interval, and `consistent` when that share is at least
/// required_fraction (0.95: a consistent filter falls outside a 95 % interval at 5 % of the
/// steps by chance).
struct ConsistencyVerdict {
  AneesInterval interval;
  double inside_fraction = 0;
  int steps = 0;
  bool consistent = false;
};
ConsistencyVerdict aneesVerdict(const std::vector<double>& anees_per_step, double dof, int runs,
                                double confidence = 0.95, double required_fraction = 0.95);

/// The share of steps whose (single-run) NEES lies inside the two-sided `confidence` band of
/// chi-square(dof): a single replay's version of the verdict.
double shareInsideChiSquareBand(const std::vector<double>& nees_per_step, double dof,
                                double confidence = 0.95);

}  // namespace ocslam::eval
