#pragma once
// How far a reference (a batch MAP solution) is from the recording's own truth, when it has
// one (MRCLAM's Vicon, a simulation): a reference worse than the filters it grades says nothing
// about them (docs/map.md, "The reference's own error").

#include <Eigen/Core>
#include <map>
#include <vector>

#include "ocslam/core/pose2.h"
#include "ocslam/core/recording.h"
#include "ocslam/core/se2.h"

namespace ocslam::eval {

struct ReferenceTruthError {
  int poses = 0, landmarks = 0;        ///< compared (steps with truth; landmarks in both)
  double position_rmse_m = 0;          ///< as the reference is
  double heading_rmse_rad = 0;         ///< as the reference is (wrapped differences)
  double landmark_rmse_m = 0;          ///< as the reference is
  core::Se2d T_truth_ref;              ///< core::fitSe2 of the reference positions onto the truth
  double aligned_position_rmse_m = 0;  ///< after that fit
  double aligned_heading_rmse_rad = 0;
  double aligned_landmark_rmse_m = 0;
};

/// The errors of `poses` (one per step) and `landmarks` against recording.truth and
/// recording.truth_landmarks, without and with the SE(2) alignment. Throws
/// std::invalid_argument when the recording has no truth.
ReferenceTruthError referenceTruthError(const core::Recording& recording,
                                        const std::vector<core::Pose2>& poses,
                                        const std::map<int, Eigen::Vector2d>& landmarks);

}  // namespace ocslam::eval
