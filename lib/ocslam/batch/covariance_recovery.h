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
// of columns (in R's elimination order) therefore needs R's rows and columns from the first of
// them on alone: it is the inverse of the Schur complement R_22^T R_22 of the leading block.
// The smoother orders what it must report (newest pose, landmarks) last, so that block is all
// it ever recovers.

#include <Eigen/Core>
#include <vector>

#include "ocslam/batch/sparse_sqrt_information.h"

namespace ocslam::batch {

/// The joint marginal covariance of the columns from `first` to the end of R's elimination order
/// (SqrtInformation::trailingFactor: `first` a chain group's first column or a block column),
/// by the recursion above (every entry computed once, from the last column backwards). Returns
/// a symmetric matrix in that order and, if `columns`, the id of each of its columns.
Eigen::MatrixXd recoverTrailingCovariance(const SqrtInformation& R, int first,
                                          std::vector<int>* columns = nullptr);

}  // namespace ocslam::batch
