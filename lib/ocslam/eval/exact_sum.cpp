#include "ocslam/eval/exact_sum.h"

#include <cmath>
#include <utility>

namespace ocslam::eval {

void ExactSum::add(double x) {
  if (!std::isfinite(x)) {
    special_ += x;
    has_special_ = true;
    return;
  }
  // Two-sum of x with each partial, keeping the non-zero low parts (Shewchuk's grow-expansion).
  std::size_t kept = 0;
  for (std::size_t i = 0; i < partials_.size(); ++i) {
    double y = partials_[i];
    if (std::abs(x) < std::abs(y)) std::swap(x, y);
    const double hi = x + y;
    const double lo = y - (hi - x);
    if (lo != 0.0) partials_[kept++] = lo;
    x = hi;
  }
  partials_.resize(kept);
  if (!std::isfinite(x)) {  // overflow of the running partial
    special_ += x;
    has_special_ = true;
    return;
  }
  partials_.push_back(x);
}

void ExactSum::add(const ExactSum& other) {
  for (double p : other.partials_) add(p);
  if (other.has_special_) {
    special_ += other.special_;
    has_special_ = true;
  }
}

double ExactSum::value() const {
  if (has_special_) return special_;
  std::size_t n = partials_.size();
  if (n == 0) return 0.0;
  double hi = partials_[--n], lo = 0.0;
  while (n > 0) {  // add from the top until the sum is inexact
    const double x = hi, y = partials_[--n];
    hi = x + y;
    lo = y - (hi - x);
    if (lo != 0.0) break;
  }
  // Round half to even when the rest of the expansion pushes past the halfway point.
  if (n > 0 && ((lo < 0.0 && partials_[n - 1] < 0.0) || (lo > 0.0 && partials_[n - 1] > 0.0))) {
    const double y = lo * 2.0, x = hi + y;
    if (y == x - hi) hi = x;
  }
  return hi;
}

ExactSum ExactSum::fromParts(const std::vector<double>& partials, double special,
                             bool has_special) {
  ExactSum s;
  for (double p : partials) s.add(p);  // re-normalises whatever was stored
  if (has_special) {
    s.special_ += special;
    s.has_special_ = true;
  }
  return s;
}

}  // namespace ocslam::eval
