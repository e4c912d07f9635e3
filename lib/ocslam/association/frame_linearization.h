#pragma once
// FrameLinearization: one frame's observations linearised against the mapped landmarks, the
// product of steps 1 and 2 of association/data_associator.h that both pairing methods (nearest
// neighbour, association::Jcbb) read: every landmark's predicted measurement, Jacobians and
// innovation covariance at the robot the frame is associated against, and the individually
// compatible (observation, landmark) pairs by increasing distance (docs/association.md,
// "Method").

#include <Eigen/Core>
#include <vector>

#include "ocslam/core/types.h"
#include "ocslam/estimators/frame_prediction.h"

namespace ocslam::association {

/// One (observation, target) pair and its squared Mahalanobis distance; the target is a
/// landmark slot (pairing) or a candidate (association::CandidateTracker). Ordered by
/// increasing d2, ties by observation, then target, so that every sort is deterministic.
struct Pairing {
  double d2;
  int obs;
  int target;
  bool operator<(const Pairing& o) const {
    if (d2 != o.d2) return d2 < o.d2;
    return obs != o.obs ? obs < o.obs : target < o.target;
  }
};

/// A mapped landmark linearised at the robot of the frame: z_hat = h(x_R, p_L), H = [H_R H_L],
/// the robot-landmark cross-covariance after the robot's Phi and S = H P H^T without R.
struct LandmarkLinearization {
  MeasVec z_hat;
  MeasJacRobot H_R;
  MeasJacLandmark H_L;
  Eigen::Matrix<double, 3, 2> P_RL;  ///< robot-landmark cross-covariance (after Phi)
  MeasCov S;                         ///< H P H^T, without R
};

struct FrameLinearization {
  estimators::RobotPrediction robot;         ///< the robot the frame is associated against
  int m = 0;                                 ///< measurement dimension
  std::vector<LandmarkLinearization> slots;  ///< one per landmark slot of the state
  std::vector<Pairing> compatible;           ///< d2 <= chi2(m, gate), by increasing d2
};

}  // namespace ocslam::association
