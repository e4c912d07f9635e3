#include "ocslam/core/chi_square.h"

#include <cmath>
#include <stdexcept>

namespace ocslam::core {
namespace {

/// The gamma function's series and continued fraction stop when a term changes the result by
/// less than this (relative): below double precision (1.1e-16), so the result is converged.
constexpr double kGammaRelativeTolerance = 1e-16;
/// A cap on their terms: it only bounds a call that would not converge.
constexpr int kGammaMaxTerms = 1000;
/// The quantile's bisection: it starts from [0, dof + 10 sqrt(2 dof) + 10] (mean plus ten
/// standard deviations, plus 10 for small dof), doubled until it holds p, and stops when the
/// bracket is narrower than kQuantileAbsoluteTolerance (the |error| < 1e-10 of chi_square.h) or
/// after kQuantileMaxSteps halvings (enough to reach it from any bracket below 1e48).
constexpr double kQuantileBracketWidths = 10.0;
constexpr double kQuantileAbsoluteTolerance = 1e-12;
constexpr int kQuantileMaxSteps = 200;

// Regularised lower incomplete gamma P(a, x): series for x < a + 1, continued fraction else.
double regularizedGammaP(double a, double x) {
  if (x <= 0) return 0.0;
  const double log_prefactor = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1.0) {
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < kGammaMaxTerms; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::abs(term) < kGammaRelativeTolerance * std::abs(sum)) break;
    }
    return sum * std::exp(log_prefactor);
  }
  // Lentz's continued fraction for Q(a, x).
  const double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < kGammaMaxTerms; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < kGammaRelativeTolerance) break;
  }
  return 1.0 - std::exp(log_prefactor) * h;
}

}  // namespace

double chiSquareCdf(double x, double dof) {
  if (dof <= 0) throw std::invalid_argument("chi-square needs dof > 0");
  return regularizedGammaP(0.5 * dof, 0.5 * x);
}

double chiSquareQuantile(double p, double dof) {
  if (!(p > 0 && p < 1)) throw std::invalid_argument("chi-square quantile needs 0 < p < 1");
  double lo = 0.0,
         hi = dof + kQuantileBracketWidths * std::sqrt(2.0 * dof) + kQuantileBracketWidths;
  while (chiSquareCdf(hi, dof) < p) hi *= 2.0;
  for (int i = 0; i < kQuantileMaxSteps && hi - lo > kQuantileAbsoluteTolerance; ++i) {
    const double mid = 0.5 * (lo + hi);
    (chiSquareCdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace ocslam::core
