#pragma once
// Recording: what every loader and the simulator produce, and all that estimators, the batch
// MAP solver and the metrics ever see. A recording carries its own motion and measurement
// models, so the same estimator code serves every dataset.
//
// Processing order (docs/conventions.md): pose k exists at time steps[k].t. The estimator starts
// at `start`, processes steps[0].observations, then for k = 1, 2, ... propagates with
// steps[k-1].control over dt = steps[k].t - steps[k-1].t and processes steps[k].observations in
// order. The last step's control is never applied.

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "ocslam/core/measurement_model.h"
#include "ocslam/core/motion_model.h"
#include "ocslam/core/pose2.h"
#include "ocslam/core/types.h"

namespace ocslam::core {

/// One landmark measurement taken at a pose.
struct Observation {
  int landmark_id = -1;  ///< >= 0; -1 when the source carries no correspondence
  MeasVec z;             ///< measurement, in the recording's measurement model
  MeasCov R;             ///< its noise covariance
  int line = 0;          ///< source line (0 if synthetic), for messages
};

/// One robot pose of the recording and the control that leaves it.
struct Step {
  double t = 0.0;
  ControlVec control;  ///< o_m,k: applied from this pose to the next
  ControlCov Q;        ///< covariance of the control noise w_k
  std::vector<Observation> observations;
};

/// A landmark whose map position is known independently (KNOWN lines, surveyed points).
struct KnownLandmark {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  double sigma = 0.0;  ///< standard deviation per axis
};

struct Recording {
  std::string source;  ///< file name or scenario name
  core::MotionModelPtr motion;
  core::MeasurementModelPtr measurement;

  Pose2 start = Pose2::Zero();
  Eigen::Matrix3d start_cov = Eigen::Matrix3d::Zero();
  std::vector<Step> steps;

  /// True robot poses, one per step (empty if the recording has none).
  std::vector<Pose2> truth;
  /// True landmark positions by id (TRUTH_CORNER, Vicon survey, simulation).
  std::map<int, Eigen::Vector2d> truth_landmarks;
  /// Independently known landmarks by id (KNOWN lines).
  std::map<int, KnownLandmark> known;

  bool hasTruth() const { return !truth.empty() && truth.size() == steps.size(); }
  std::size_t measurementCount() const;
  /// Distinct landmark ids that appear in observations.
  std::size_t landmarkCount() const;
};

}  // namespace ocslam::core
