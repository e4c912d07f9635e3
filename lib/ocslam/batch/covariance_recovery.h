#pragma once
// Marginal covariances from the square-root information factor R without inverting the whole
// information matrix (docs/estimators.md, "Incremental smoothing (isam-like)"): the recursive
// recovery of Kaess & Dellaert ("Covariance recovery from a square root information matrix for
// data association", RAS 57(12), 2009). With Sigma = (R^T R)^-1 and R upper triangular,
//
//   Sigma_ii = (1 / R_ii) (1 / R_ii - sum_{k > i, R_ik != 0} R_ik Sigma_ki)
//   Sigma_ij = -(1 / R_ii) sum_{k > i, R_ik != 0} R_ik Sigma_kj          (i < j),
//
// so an entry needs only entries of later rows at R's sparsity. The marginal of a trailing set
// of columns [first, n) therefore needs R's rows and columns >= first alone: it is the inverse
// of the Schur complement R_22^T R_22 of the leading block. The smoother orders what it must
// report (landmarks, newest pose) last, so that block is all it ever recovers.

#include <Eigen/Core>

#include "ocslam/batch/sparse_sqrt_information.h"

namespace ocslam::batch {

/// The joint marginal covariance of columns [first, R.size()), first >= R.tailStart(), by the
/// recursion above (every entry computed once, from the last column backwards). Returns a
/// (size - first) square symmetric matrix.
Eigen::MatrixXd recoverTrailingCovariance(const SqrtInformation& R, int first);

}  // namespace ocslam::batch
