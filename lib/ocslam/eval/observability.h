#pragma once
// The observability matrix (54) of an estimator's own linearised system, built from the
// Jacobians it logged (EstimatorOptions::log_jacobians), and its numerical nullspace.
//   M = [H_ko; H_ko+1 Phi_ko; ...; H_ko+k Phi_ko+k-1 ... Phi_ko]
// with Phi = blkdiag(Phi_R, I) (37) and H nonzero on the robot and one landmark (40), so each
// block row is [H_R Psi_R, 0, ..., H_L, ..., 0] with Psi_R the product of robot Jacobians since
// the first logged measurement.

#include <Eigen/Core>
#include <vector>

#include "ocslam/estimators/estimator.h"

namespace ocslam::eval {

struct NullspaceAnalysis {
  int dimension = 0;                ///< singular values below tolerance * sigma_max
  Eigen::VectorXd singular_values;  ///< descending
  Eigen::MatrixXd nullspace;        ///< orthonormal basis (columns)
  /// The right singular vectors of the three smallest singular values (fewer if n < 3): the
  /// nullspace when its dimension is 3, else the three least observable directions.
  Eigen::MatrixXd weakest;
  double tolerance = 0;
};

/// Builds M from a Jacobian log over `landmark_count` landmarks. `max_step` (>= 0) stops at
/// that step (the matrix of the interval [k_o, max_step]).
Eigen::MatrixXd observabilityMatrix(const std::vector<estimators::JacobianRecord>& log,
                                    int landmark_count, int max_step = -1);

/// Numerical nullspace of M by QR then SVD; `relative_tolerance` of the largest singular value.
NullspaceAnalysis analyzeNullspace(const Eigen::MatrixXd& M, double relative_tolerance = 1e-9);

/// The true unobservable directions at a state x: N = [I2, J p_R; 0 0 1; I2, J p_L1; ...].
Eigen::MatrixXd trueNullspace(const Eigen::VectorXd& x);

/// Largest principal angle (rad) between the column spans of A and B (same dimension).
double subspaceAngle(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B);

}  // namespace ocslam::eval
