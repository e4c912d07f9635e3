#pragma once
// ExactSum: the exact sum of any number of doubles (Shewchuk's non-overlapping expansion, as
// Python's math.fsum), rounded once when read. The value is the correctly rounded sum of the
// multiset of added numbers, so it does not depend on the order of the additions or on how
// they were grouped: two ExactSums merged give bit for bit the sum of one that saw every
// number. This is what lets Monte-Carlo shards merge into exactly the numbers of one
// unsharded study (docs/sharding.md).
//
// Non-finite inputs (and the overflow of a partial, only for sums beyond ~1e308) are kept in
// a separate ordinary sum that the value then is (inf or NaN), which is also order-free.

#include <vector>

namespace ocslam::eval {

class ExactSum {
 public:
  void add(double x);
  /// Adds every number `other` has seen (exactly).
  void add(const ExactSum& other);
  /// The correctly rounded (round-half-even) sum; 0 when nothing was added.
  double value() const;

  /// The expansion (non-overlapping, increasing magnitude) and the non-finite part, for
  /// serialisation; fromParts(partials(), special(), hasSpecial()) restores the sum exactly.
  const std::vector<double>& partials() const { return partials_; }
  double special() const { return special_; }
  bool hasSpecial() const { return has_special_; }
  static ExactSum fromParts(const std::vector<double>& partials, double special, bool has_special);

 private:
  std::vector<double> partials_;
  double special_ = 0.0;
  bool has_special_ = false;
};

}  // namespace ocslam::eval
