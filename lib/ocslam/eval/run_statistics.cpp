#include "ocslam/eval/run_statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "ocslam/core/chi_square.h"

namespace ocslam::eval {

double quantile(std::vector<double> values, double p) {
  if (!(p >= 0.0 && p <= 1.0)) throw std::invalid_argument("quantile: p outside [0, 1]");
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double h = p * static_cast<double>(values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

Distribution distributionOf(const std::vector<double>& values) {
  Distribution d;
  d.count = static_cast<int>(values.size());
  if (values.empty()) return d;
  d.median = quantile(values, 0.5);
  d.p05 = quantile(values, 0.05);
  d.p95 = quantile(values, 0.95);
  d.min = *std::min_element(values.begin(), values.end());
  d.max = *std::max_element(values.begin(), values.end());
  return d;
}

double DivergenceRule::threshold() const { return core::chiSquareQuantile(probability, dof); }

int DivergenceRule::window(int steps) const {
  const int w = std::max(min_window, static_cast<int>(std::ceil(window_fraction * steps)));
  return std::min(w, steps);
}

bool hasDiverged(const std::vector<double>& pose_nees, const DivergenceRule& rule) {
  const int steps = static_cast<int>(pose_nees.size());
  if (steps == 0) return false;
  const double threshold = rule.threshold();
  const int window = rule.window(steps);
  int above = 0;
  for (int k = steps - window; k < steps; ++k)
    if (pose_nees[k] > threshold) ++above;
  return above > rule.share_above * window;
}

AneesInterval aneesInterval(double dof, int runs, double confidence) {
  if (runs < 1) throw std::invalid_argument("ANEES interval: runs < 1");
  if (!(confidence > 0.0 && confidence < 1.0))
    throw std::invalid_argument("ANEES interval: confidence outside (0, 1)");
  const double n = dof * runs;
  return {core::chiSquareQuantile(0.5 * (1.0 - confidence), n) / runs,
          core::chiSquareQuantile(0.5 * (1.0 + confidence), n) / runs};
}

ConsistencyVerdict aneesVerdict(const std::vector<double>& anees_per_step, double dof, int runs,
                                double confidence, double required_fraction) {
  ConsistencyVerdict v;
  v.interval = aneesInterval(dof, runs, confidence);
  v.steps = static_cast<int>(anees_per_step.size());
  int inside = 0;
  for (double a : anees_per_step)
    if (a >= v.interval.lo && a <= v.interval.hi) ++inside;
  v.inside_fraction = v.steps > 0 ? static_cast<double>(inside) / v.steps : 0.0;
  v.consistent = v.steps > 0 && v.inside_fraction >= required_fraction;
  return v;
}

double shareInsideChiSquareBand(const std::vector<double>& nees_per_step, double dof,
                                double confidence) {
  if (nees_per_step.empty()) return 0.0;
  const AneesInterval band = aneesInterval(dof, 1, confidence);
  int inside = 0;
  for (double e : nees_per_step)
    if (e >= band.lo && e <= band.hi) ++inside;
  return static_cast<double>(inside) / static_cast<double>(nees_per_step.size());
}

}  // namespace ocslam::eval
