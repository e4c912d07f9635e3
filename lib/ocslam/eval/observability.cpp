#include "ocslam/eval/observability.h"

#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "ocslam/core/pose2.h"

namespace ocslam::eval {

Eigen::MatrixXd observabilityMatrix(const std::vector<estimators::JacobianRecord>& log,
                                    int landmark_count, int max_step) {
  const int n = 3 + 2 * landmark_count;
  int rows = 0;
  bool started = false;
  for (const auto& r : log) {
    if (max_step >= 0 && r.step > max_step) break;
    if (!r.propagation) {
      started = true;
      rows += static_cast<int>(r.H_R.rows());
    }
  }
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(rows, n);
  Eigen::Matrix3d Psi = Eigen::Matrix3d::Identity();
  started = false;
  int row = 0;
  for (const auto& r : log) {
    if (max_step >= 0 && r.step > max_step) break;
    if (r.propagation) {
      if (started) Psi = r.Phi_R * Psi;  // Phi_k ... Phi_ko
      continue;
    }
    started = true;
    if (r.slot < 0 || r.slot >= landmark_count) continue;
    const int m = static_cast<int>(r.H_R.rows());
    M.block(row, 0, m, 3) = r.H_R * Psi;
    M.block(row, 3 + 2 * r.slot, m, 2) = r.H_L;
    row += m;
  }
  return M.topRows(row);
}

NullspaceAnalysis analyzeNullspace(const Eigen::MatrixXd& M, double relative_tolerance) {
  NullspaceAnalysis out;
  const int n = static_cast<int>(M.cols());
  Eigen::MatrixXd R;
  if (M.rows() > n) {
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(M);
    R = qr.matrixQR().topRows(n).triangularView<Eigen::Upper>();
  } else {
    R = M;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(R, Eigen::ComputeFullV);
  Eigen::VectorXd s = Eigen::VectorXd::Zero(n);
  s.head(svd.singularValues().size()) = svd.singularValues();
  out.singular_values = s;
  out.tolerance = relative_tolerance * (s.size() ? s(0) : 0.0);
  int rank = 0;
  for (int i = 0; i < n; ++i)
    if (s(i) > out.tolerance) ++rank;
  out.dimension = n - rank;
  out.nullspace = svd.matrixV().rightCols(out.dimension);
  out.weakest = svd.matrixV().rightCols(std::min(3, n));
  return out;
}

Eigen::MatrixXd trueNullspace(const Eigen::VectorXd& x) {
  const int n = static_cast<int>(x.size());
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(n, 3);
  N.block<2, 2>(0, 0).setIdentity();
  N.block<2, 1>(0, 2) = core::perp(x.head<2>());
  N(2, 2) = 1.0;
  for (int i = 3; i + 1 < n; i += 2) {
    N.block<2, 2>(i, 0).setIdentity();
    N.block<2, 1>(i, 2) = core::perp(x.segment<2>(i));
  }
  return N;
}

double subspaceAngle(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  const Eigen::MatrixXd Qa = Eigen::HouseholderQR<Eigen::MatrixXd>(A).householderQ() *
                             Eigen::MatrixXd::Identity(A.rows(), A.cols());
  const Eigen::MatrixXd Qb = Eigen::HouseholderQR<Eigen::MatrixXd>(B).householderQ() *
                             Eigen::MatrixXd::Identity(B.rows(), B.cols());
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Qa.transpose() * Qb);
  const double c = std::clamp(svd.singularValues().minCoeff(), -1.0, 1.0);
  return std::acos(c);
}

}  // namespace ocslam::eval
