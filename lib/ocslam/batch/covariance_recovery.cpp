#include "ocslam/batch/covariance_recovery.h"

namespace ocslam::batch {

Eigen::MatrixXd recoverTrailingCovariance(const SqrtInformation& R, int first,
                                          std::vector<int>* columns) {
  // The trailing rows are dense, so the recursion's entries are all those of
  // Sigma = T^-1 T^-T for the trailing triangle T: computed blocked (a triangular inverse, then
  // a symmetric product), the same equations evaluated in cache-sized blocks.
  const Eigen::MatrixXd T = R.trailingFactor(first, columns);
  const int m = static_cast<int>(T.rows());
  Eigen::MatrixXd Tinv = Eigen::MatrixXd::Identity(m, m);
  T.triangularView<Eigen::Upper>().solveInPlace(Tinv);
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(m, m);
  S.selfadjointView<Eigen::Lower>().rankUpdate(Tinv);
  S.triangularView<Eigen::StrictlyUpper>() = S.transpose();
  return S;
}

}  // namespace ocslam::batch
