#include "ocslam/batch/covariance_recovery.h"

#include <stdexcept>

namespace ocslam::batch {

Eigen::MatrixXd recoverTrailingCovariance(const SqrtInformation& R, int first) {
  const int n = R.size();
  if (first < R.tailStart() || first > n)
    throw std::invalid_argument("recoverTrailingCovariance: columns outside the tail");
  const int m = n - first, off = first - R.tailStart();
  // The tail is dense, so the recursion's entries are all those of Sigma = T^-1 T^-T for the
  // tail's trailing triangle T: computed blocked (a triangular inverse, then a symmetric
  // product), the same equations evaluated in cache-sized blocks.
  const Eigen::MatrixXd T = R.tailBlock().block(off, off, m, m).triangularView<Eigen::Upper>();
  Eigen::MatrixXd Tinv = Eigen::MatrixXd::Identity(m, m);
  T.triangularView<Eigen::Upper>().solveInPlace(Tinv);
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(m, m);
  S.selfadjointView<Eigen::Lower>().rankUpdate(Tinv);
  S.triangularView<Eigen::StrictlyUpper>() = S.transpose();
  return S;
}

}  // namespace ocslam::batch
