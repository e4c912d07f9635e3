#pragma once
// FramePrediction: an estimator's answer to "what will the state be at the next pose, before I
// propagate to it?", the question a data association asks when it guesses the landmarks of the
// next frame (docs/association.md, "In the replay engine"). Estimator::predictNextFrame gives
// it; association::DataAssociator::predictIds reads it. Declared here, below the association
// layer, so that the data goes one way: estimator -> prediction -> associator.

#include <Eigen/Core>

#include "ocslam/core/pose2.h"
#include "ocslam/estimators/slam_state.h"

namespace ocslam::estimators {

/// The robot at the next pose as one EKF propagation predicts it: the pose, its covariance
/// P_RR (33) and the robot Jacobian Phi that carries the robot-landmark cross-covariances
/// (P_RL <- Phi P_RL (32)). Identity Phi and the state's own robot block: no propagation.
struct RobotPrediction {
  core::Pose2 x = core::Pose2::Zero();
  Eigen::Matrix3d P_RR = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d Phi = Eigen::Matrix3d::Identity();
};

/// The state at the next pose as an association of that pose's frame reads it: the predicted
/// robot, and the landmark marginals of `landmarks` (means, P_LL, the landmark-landmark blocks
/// and the cross-covariances P_RL before Phi), which a propagation leaves unchanged. The reader
/// forms Phi P_RL itself. `landmarks` is the estimator's state (not owned): valid until the
/// estimator's next call.
struct FramePrediction {
  RobotPrediction robot;
  const SlamState* landmarks = nullptr;
};

}  // namespace ocslam::estimators
