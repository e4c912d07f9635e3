#pragma once
// The Kalman form of the incremental smoother's rows (docs/estimators.md, "Incremental smoothing
// (isam-like)", "Covariances"): between batch steps the state's joint marginal of [newest pose;
// landmarks] is updated by the same whitened rows that enter R (unit noise), so that it equals
// the marginal of the current R: (32)-(33) for an odometry row, the terms of (21)-(24) for a
// measurement or KNOWN prior row, (49)-(51) for a new landmark's row; after a batch step the
// marginal is recovered from R itself.
// Internal to batch/isam_like*.cpp and batch/isam16.cpp.

#include <Eigen/Core>

#include "ocslam/batch/isam_graph.h"
#include "ocslam/core/types.h"
#include "ocslam/estimators/slam_state.h"

namespace ocslam::batch {

/// (32)-(33) for the odometry row `l` (whitened Jacobians A, old pose, and B, new pose):
/// Phi = -B^-1 A (0 if the old pose is held) and the added noise B^-1 B^-T, the old pose
/// marginalised. Updates the robot block and its cross-covariance of `state`'s covariance.
void propagateMarginal(const IsamGraph::Linearization& l, bool old_pose_held,
                       estimators::SlamState* state);

/// The whitened innovation -r of a measurement or prior row.
MeasVec whitenedInnovation(const IsamGraph::Linearization& l);

/// The terms of (21)-(24) for the measurement row `l` on the robot and landmark `slot`
/// (H = [H_R H_L], unit noise): P H^T into the first n rows and 2 columns of *PHt (grown if
/// needed); returns S = H P H^T + I.
MeasCov measurementInnovation(const estimators::SlamState& state, int slot,
                              const IsamGraph::Linearization& l, Eigen::MatrixXd* PHt);

/// The same for a KNOWN prior's row on landmark `slot` alone (H = W_known).
MeasCov priorInnovation(const estimators::SlamState& state, int slot,
                        const IsamGraph::Linearization& l, Eigen::MatrixXd* PHt);

/// (49)-(51) for a new landmark exactly determined by the measurement row `l`:
/// A_x = -H_L^-1 H_R, P_LL = H_L^-1 (H_R P_RR H_R^T + I) H_L^-T (symmetrised).
void newLandmarkMarginal(const estimators::SlamState& state, const IsamGraph::Linearization& l,
                         Eigen::Matrix<double, 2, 3>* A_x, Eigen::Matrix2d* P_LL);

/// The joint marginal of [newest pose; landmarks] recovered from R's tail after a batch step
/// (batch/covariance_recovery.h: the tail is exactly those columns then) into `state`'s
/// covariance, each column at its state index. False (the covariance left as it was) if the
/// recovered marginal is not finite.
bool recoverStateMarginal(const IsamGraph& graph, estimators::SlamState* state);

}  // namespace ocslam::batch
