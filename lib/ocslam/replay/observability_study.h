#pragma once
// ocslam-observability's computation (docs/observability.md): each estimator's observability
// matrix (54) from its own logged Jacobians, cut at chosen steps, with the dimension of its
// numerical nullspace, the singular values that decide it and, when the recording has TRUTH,
// the largest principal angle between that nullspace and the true one.

#include <string>
#include <vector>

#include "ocslam/core/recording.h"

namespace ocslam::replay {

/// Whether estimator `name` logs the Jacobians (54) is built from. Not the full-state UKF (no
/// per-block Jacobians) nor the smoother (it relinearises every factor at each re-solve).
/// The estimator's descriptor says so (registry::EstimatorDescriptor::logs_jacobians).
bool estimatorLogsJacobians(const std::string& name);

struct ObservabilityRow {
  int step = 0;
  std::string estimator;
  int state_dim = 0, nullspace_dim = 0;
  std::vector<double> smallest;  ///< relative singular values, smallest first (up to 6)
  double largest_singular_value = 0;
  double angle_to_true_rad = -1;  ///< -1: not available (no TRUTH, or nullspace not 3-D)
  double weakest3_angle_to_true_rad = -1;
  /// Non-empty when the matrix (54) of this step is not finite (the estimator's state diverged):
  /// the row carries no numbers, and the estimator's later steps are not studied.
  std::string failure;
  /// The i-th smallest relative singular value (1: the smallest); 1 beyond the state size.
  double smallestAt(int i) const;
};

/// Steps to report at: `steps` (each <= the last), every `every`-th step (0: none) and the
/// last step when `every` > 0 or `steps` is empty; sorted, unique. Throws
/// std::invalid_argument for a step beyond the last.
std::vector<int> reportSteps(std::vector<int> steps, int every, int last);

/// The rows of every estimator of `names` that logs Jacobians (the others are skipped), at
/// `steps`; `tolerance` relative to the largest singular value.
std::vector<ObservabilityRow> observabilityStudy(const core::Recording& recording,
                                                 const std::vector<std::string>& names,
                                                 const std::vector<int>& steps, double tolerance);

}  // namespace ocslam::replay
