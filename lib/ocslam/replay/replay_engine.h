#pragma once
// The replay engine: drives one estimator through a Recording in the order of
// docs/conventions.md and keeps what the reports need: the per-step robot estimate and
// covariance, the final map, the counters and the CPU time of the estimator calls only.
//
// With a DataAssociator (ReplayOptions::associator) each step's observations are copied,
// associated against the estimator's state after the propagation to that step, and the
// accepted ones observed: first those of landmarks already in the state, then the new ones.
// The association is part of the estimator's work, so its CPU time counts in cpu_time_s (and is
// also reported alone). The OC-EKF's propagation needs the ids of the next pose's landmarks
// (Estimator::readsUpcomingLandmarkIds, handed over by setUpcomingLandmarkIds before each
// propagation) before the association runs; for such an estimator they are guessed by
// DataAssociator::predictIds against the estimator's own prediction of its state at the next
// pose (Estimator::predictNextFrame; ReplayOptions::predict_next_ids): the estimator answers,
// the associator guesses, the engine only passes the ids on. The other estimators get no ids
// and skip that pass.
// Without an associator they are the recording's ids of the next step.
// Without an associator, observations with landmark_id < 0 are skipped by the estimators.

#include <Eigen/Core>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "ocslam/association/data_associator.h"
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
                            ///< (and the associator's, when there is one)

  // With an associator only:
  bool associated = false;
  association::AssociatorCounters association;  ///< the associator's counters at the end
  double association_cpu_time_s = 0.0;          ///< the part of cpu_time_s spent associating
  /// The id each observation was given, in recording order (step by step, observation by
  /// observation); -1 for the ones dropped (ambiguous, provisional).
  std::vector<int> associated_ids;
};

/// Called after every step with the step index and the estimator's state (not timed).
using StepCallback = std::function<void(int step, const estimators::SlamState& state)>;

struct ReplayOptions {
  StepCallback on_step;  ///< may be empty
  /// Associates every step's observations (not owned; reset at the start). nullptr: the
  /// recording's ids are used as they are.
  association::DataAssociator* associator = nullptr;
  /// With an associator: guess the next pose's landmark ids before each propagation of an
  /// estimator that reads them (the OC-EKF; see above); false passes no ids.
  bool predict_next_ids = true;
};

/// Replays `recording` through `estimator` (which is reset first).
ReplayResult replay(const core::Recording& recording, estimators::Estimator& estimator,
                    const StepCallback& on_step = nullptr);
ReplayResult replay(const core::Recording& recording, estimators::Estimator& estimator,
                    const ReplayOptions& options);

}  // namespace ocslam::replay
