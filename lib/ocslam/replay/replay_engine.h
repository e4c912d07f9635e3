#pragma once
// The replay engine: drives one estimator through a Recording in the order of
// docs/conventions.md and keeps what the reports need: the per-step robot estimate and
// covariance, the final map, the counters and the CPU time of the estimator calls only.

#include <Eigen/Core>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "ocslam/core/recording.h"
#include "ocslam/estimators/estimator.h"

namespace ocslam::replay {

/// The robot estimate after all of one step's observations.
struct StepEstimate {
  double t = 0.0;
  core::Pose2 x = core::Pose2::Zero();
  Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
};

struct MapEstimate {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  Eigen::Matrix2d P = Eigen::Matrix2d::Zero();
};

struct ReplayResult {
  std::string estimator;
  std::vector<StepEstimate> trajectory;
  std::map<int, MapEstimate> final_map;
  estimators::EstimatorCounters counters;
  double cpu_time_s = 0.0;  ///< thread CPU time spent inside the estimator's calls
};

/// Called after every step with the step index and the estimator's state (not timed).
using StepCallback = std::function<void(int step, const estimators::SlamState& state)>;

/// Replays `recording` through `estimator` (which is reset first).
ReplayResult replay(const core::Recording& recording, estimators::Estimator& estimator,
                    const StepCallback& on_step = nullptr);

/// Thread CPU time in seconds (CLOCK_THREAD_CPUTIME_ID).
double threadCpuSeconds();

}  // namespace ocslam::replay
