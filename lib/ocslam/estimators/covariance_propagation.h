#pragma once
// The robot block of a propagated covariance (33): P_RR <- Phi_R P_RR Phi_R^T + G_R Q G_R^T,
// written once for every EKF-style propagation (the EKF variants, the smoother's incremental
// step, the delayed initialiser's dead reckoning, Estimator::predictNextFrame for the association).
//
// A template over the operands' own Eigen types: each caller's products are evaluated exactly
// as the expression written at its site would be (fixed-size 3 x 3 operands stay fixed-size,
// blocks stay blocks), so the result does not change in a single bit.

#include <Eigen/Core>

namespace ocslam::estimators {

/// (33) Phi P Phi^T + G Q G^T (Phi, P: 3 x 3; G: 3 x n_o; Q: n_o x n_o).
template <class PhiT, class PT, class GT, class QT>
Eigen::Matrix3d propagateRobotCovariance(const Eigen::MatrixBase<PhiT>& Phi,
                                         const Eigen::MatrixBase<PT>& P,
                                         const Eigen::MatrixBase<GT>& G,
                                         const Eigen::MatrixBase<QT>& Q) {
  return Phi * P * Phi.transpose() + G * Q * G.transpose();
}

}  // namespace ocslam::estimators
