#pragma once
// Numerical health of a SLAM state: the cheap checks run after every step (finite robot mean
// and covariance, a positive semi-definite robot block by a closed-form 3x3 eigen solve) and the
// full ones at an interval (every entry finite, symmetric to 1e-9 relative, non-negative diagonal,
// and a PSD test by an LDLT factorisation whose pivots must not be significantly negative).

#include <optional>
#include <string>

#include "ocslam/estimators/slam_state.h"

namespace ocslam::estimators {

/// nullopt when healthy, else what failed. `full` adds the O(n^2)/O(n^3) checks.
std::optional<std::string> checkStateHealth(const SlamState& state, bool full);

}  // namespace ocslam::estimators
