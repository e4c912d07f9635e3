#include "ocslam/eval/paired_comparison.h"

#include <algorithm>
#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace ocslam::eval {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Up to this many differences the signed-rank statistic uses its exact null distribution
/// (docs/statistics.md); its counts are exact integers below 2^50.
constexpr int kExactLimit = 50;

/// (x + y) / 2, with +inf and -inf averaging to 0 (docs/statistics.md, "Hodges-Lehmann").
double average(double x, double y) {
  if (std::isinf(x) && std::isinf(y) && (x > 0) != (y > 0)) return 0.0;
  return (x + y) / 2;
}

double sign(double v) { return v > 0 ? 1.0 : v < 0 ? -1.0 : 0.0; }

/// The exact two-sided sign test: min(1, 2 P(X <= min(wins, losses))), X ~ Binomial(m, 1/2).
double signTestP(int wins, int losses) {
  const int m = wins + losses;
  if (m == 0) return 1.0;
  const boost::math::binomial_distribution<double> binomial(m, 0.5);
  return std::min(1.0, 2.0 * boost::math::cdf(binomial, std::min(wins, losses)));
}

struct SignedRank {
  double p = 1;
  bool exact = false;
};

/// The two-sided Wilcoxon signed-rank test of the differences, zeros dropped.
SignedRank signedRankTest(const std::vector<double>& d) {
  std::vector<double> nonzero;
  for (double v : d)
    if (v != 0) nonzero.push_back(v);
  const int m = static_cast<int>(nonzero.size());
  if (m == 0) return {};
  std::vector<int> order(m);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int i, int j) { return std::abs(nonzero[i]) < std::abs(nonzero[j]); });
  // Average ranks over the groups of equal |d| (+inf and -inf are of equal magnitude).
  double t_plus = 0, tie_term = 0;
  bool tied = false;
  for (int g = 0; g < m;) {
    int e = g + 1;
    while (e < m && std::abs(nonzero[order[e]]) == std::abs(nonzero[order[g]])) ++e;
    const double t = e - g;
    const double rank = (g + 1 + e) / 2.0;  // mean of the ranks g+1..e
    for (int k = g; k < e; ++k)
      if (nonzero[order[k]] > 0) t_plus += rank;
    if (t > 1) {
      tied = true;
      tie_term += (t * t * t - t) / 48.0;
    }
    g = e;
  }
  const bool zeros = m != static_cast<int>(d.size());
  if (m <= kExactLimit && !zeros && !tied) {
    const std::vector<std::uint64_t> counts = signedRankCounts(m);
    const auto t = static_cast<std::size_t>(t_plus);
    std::uint64_t below = 0, above = 0;  // #{T <= t}, #{T >= t}
    for (std::size_t s = 0; s < counts.size(); ++s) {
      if (s <= t) below += counts[s];
      if (s >= t) above += counts[s];
    }
    const double tail = std::ldexp(static_cast<double>(std::min(below, above)), -m);
    return {std::min(1.0, 2.0 * tail), true};
  }
  const double md = m;
  const double mean = md * (md + 1) / 4;
  const double var = md * (md + 1) * (2 * md + 1) / 24 - tie_term;
  if (!(var > 0)) return {};
  const double z = (t_plus - mean - 0.5 * sign(t_plus - mean)) / std::sqrt(var);
  return {std::min(1.0, std::erfc(std::abs(z) / std::sqrt(2.0))), false};
}

/// C of the Hodges-Lehmann interval [W_(C), W_(N+1-C)] for n differences (0: unbounded).
long long intervalIndex(int n, double alpha) {
  if (n <= kExactLimit) return 1 + signedRankCriticalValue(n, alpha);
  const double nd = n;
  const double c = std::floor(nd * (nd + 1) / 4 - normalQuantile(1 - alpha / 2) *
                                                      std::sqrt(nd * (nd + 1) * (2 * nd + 1) / 24));
  return c > 0 ? static_cast<long long>(c) : 0;
}

}  // namespace

std::vector<std::uint64_t> signedRankCounts(int n) {
  if (n < 0 || n > 62) throw std::invalid_argument("signedRankCounts: n outside [0, 62]");
  const std::size_t top = static_cast<std::size_t>(n) * (n + 1) / 2;
  std::vector<std::uint64_t> counts(top + 1, 0);
  counts[0] = 1;
  std::size_t reach = 0;  // the largest sum of the subsets of {1..k} so far
  for (int k = 1; k <= n; ++k) {
    reach += k;
    for (std::size_t s = reach; s >= static_cast<std::size_t>(k); --s) counts[s] += counts[s - k];
  }
  return counts;
}

int signedRankCriticalValue(int n, double alpha) {
  const std::vector<std::uint64_t> counts = signedRankCounts(n);
  int t = -1;
  std::uint64_t below = 0;
  for (std::size_t s = 0; s < counts.size(); ++s) {
    below += counts[s];
    if (std::ldexp(static_cast<double>(below), -n) > alpha / 2) break;
    t = static_cast<int>(s);
  }
  return t;
}

double normalQuantile(double p) {
  if (!(p > 0 && p < 1)) throw std::invalid_argument("normalQuantile: p outside (0, 1)");
  return boost::math::quantile(boost::math::normal_distribution<double>(), p);
}

PairedComparison comparePaired(const std::vector<PairedSample>& samples, double confidence) {
  if (!(confidence > 0 && confidence < 1))
    throw std::invalid_argument("comparePaired: confidence outside (0, 1)");
  PairedComparison r;
  r.confidence = confidence;
  r.n = static_cast<int>(samples.size());
  std::vector<double> d;
  d.reserve(samples.size());
  for (const PairedSample& s : samples) {
    if ((!s.failed_a && !std::isfinite(s.a)) || (!s.failed_b && !std::isfinite(s.b)))
      throw std::invalid_argument(
          "comparePaired: a metric of a run that did not fail is not finite");
    r.failed_a += s.failed_a;
    r.failed_b += s.failed_b;
    const double v = s.failed_a && s.failed_b ? 0.0
                     : s.failed_a             ? -kInf
                     : s.failed_b             ? kInf
                                              : s.b - s.a;
    d.push_back(v);
    r.wins += v > 0;
    r.losses += v < 0;
    r.ties += v == 0;
  }
  r.sign_p = signTestP(r.wins, r.losses);
  const SignedRank w = signedRankTest(d);
  r.wilcoxon_p = w.p;
  r.wilcoxon_exact = w.exact;

  // Hodges-Lehmann over every pair (zeros included): the Walsh averages, sorted.
  std::vector<double> walsh;
  walsh.reserve(d.size() * (d.size() + 1) / 2);
  for (std::size_t i = 0; i < d.size(); ++i)
    for (std::size_t j = i; j < d.size(); ++j) walsh.push_back(average(d[i], d[j]));
  std::sort(walsh.begin(), walsh.end());
  const std::size_t count = walsh.size();
  r.ci_low = -kInf;
  r.ci_high = kInf;
  if (count == 0) {
    r.estimate = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  r.estimate = count % 2 ? walsh[count / 2] : average(walsh[count / 2 - 1], walsh[count / 2]);
  const long long c = std::min<long long>(intervalIndex(r.n, 1 - confidence),
                                          static_cast<long long>((count + 1) / 2));
  if (c > 0) {
    r.ci_low = walsh[static_cast<std::size_t>(c - 1)];
    r.ci_high = walsh[count - static_cast<std::size_t>(c)];
  }
  return r;
}

}  // namespace ocslam::eval
