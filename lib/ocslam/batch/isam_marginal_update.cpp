#include "ocslam/batch/isam_marginal_update.h"

#include <Eigen/LU>
#include <vector>

#include "ocslam/batch/covariance_recovery.h"

namespace ocslam::batch {

using estimators::SlamState;

namespace {

using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
using RowMat23 = Eigen::Matrix<double, 2, 3, Eigen::RowMajor>;
using RowMat2 = Eigen::Matrix<double, 2, 2, Eigen::RowMajor>;

}  // namespace

void propagateMarginal(const IsamGraph::Linearization& l, bool old_pose_held, SlamState* state) {
  const Eigen::Map<const RowMat3> A(l.J[0].data()), B(l.J[1].data());
  const Eigen::Matrix3d Binv = B.inverse();
  // 1. Phi = -B^-1 A, the added noise B^-1 B^-T.
  const Eigen::Matrix3d Phi = old_pose_held ? Eigen::Matrix3d::Zero() : Eigen::Matrix3d(-Binv * A);
  auto P = state->cov();
  const int n = state->dim();
  // 2. (32): P_RR <- Phi P_RR Phi^T + B^-1 B^-T.
  const Eigen::Matrix3d P_RR =
      Phi * P.topLeftCorner<3, 3>() * Phi.transpose() + Binv * Binv.transpose();
  // 3. (33): P_RL <- Phi P_RL.
  if (n > 3) {
    const Eigen::MatrixXd P_RL = Phi * P.topRightCorner(3, n - 3);
    P.topRightCorner(3, n - 3) = P_RL;
    P.bottomLeftCorner(n - 3, 3) = P_RL.transpose();
  }
  P.topLeftCorner<3, 3>() = 0.5 * (P_RR + P_RR.transpose());
}

MeasVec whitenedInnovation(const IsamGraph::Linearization& l) {
  return -Eigen::Map<const Eigen::Vector2d>(l.r.data());
}

MeasCov measurementInnovation(const SlamState& state, int slot, const IsamGraph::Linearization& l,
                              Eigen::MatrixXd* PHt) {
  const Eigen::Map<const RowMat23> HR(l.J[0].data());
  const Eigen::Map<const Eigen::Matrix2d> HL_col(l.J[1].data());
  const Eigen::Matrix2d HL = HL_col.transpose();  // the 2 x 2 block is stored row-major
  const int L = SlamState::index(slot);
  const int n = state.dim();
  const auto P = state.cov();
  if (PHt->rows() < n) PHt->resize(2 * n, kMaxMeasurementDim);
  // 1. P H^T from the 5 non-zero columns of H.
  PHt->topRows(n).leftCols(2).noalias() =
      P.leftCols<3>() * HR.transpose() + P.middleCols<2>(L) * HL.transpose();
  // 2. S = H P H^T + I (unit noise: the row is whitened).
  return HR * PHt->topRows<3>().leftCols(2) + HL * PHt->middleRows<2>(L).leftCols(2) +
         Eigen::Matrix2d::Identity();
}

MeasCov priorInnovation(const SlamState& state, int slot, const IsamGraph::Linearization& l,
                        Eigen::MatrixXd* PHt) {
  // The prior's row on the landmark alone: H = W_known (2 x 2), unit noise.
  const Eigen::Map<const RowMat2> Hk(l.J[0].data());
  const int L = SlamState::index(slot);
  const int n = state.dim();
  const auto P = state.cov();
  if (PHt->rows() < n) PHt->resize(2 * n, kMaxMeasurementDim);
  PHt->topRows(n).leftCols(2).noalias() = P.middleCols<2>(L) * Hk.transpose();
  return Hk * PHt->middleRows<2>(L).leftCols(2) + Eigen::Matrix2d::Identity();
}

void newLandmarkMarginal(const SlamState& state, const IsamGraph::Linearization& l,
                         Eigen::Matrix<double, 2, 3>* A_x, Eigen::Matrix2d* P_LL) {
  const Eigen::Map<const RowMat23> HR(l.J[0].data());
  const Eigen::Map<const Eigen::Matrix2d> HL_col(l.J[1].data());
  const Eigen::Matrix2d HL = HL_col.transpose();  // the 2 x 2 block is stored row-major
  const Eigen::Matrix2d Hinv = HL.inverse();
  // (50): P_LL = H_L^-1 (H_R P_RR H_R^T + I) H_L^-T; (49): A_x = -H_L^-1 H_R.
  const Eigen::Matrix2d P = Hinv *
                            (HR * state.robotCov() * HR.transpose() + Eigen::Matrix2d::Identity()) *
                            Hinv.transpose();
  *A_x = -Hinv * HR;
  *P_LL = 0.5 * (P + P.transpose());
}

bool recoverStateMarginal(const IsamGraph& graph, SlamState* state) {
  const IsamGraph& g = graph;
  if (g.R.tailSize() == 0) return true;
  std::vector<int> columns;
  const Eigen::MatrixXd S = recoverTrailingCovariance(g.R, g.R.tailStart(), &columns);
  if (!S.allFinite()) return false;
  // 1. The state index of every tail column (by its id).
  std::vector<int> index_of(g.R.size(), -1);
  const IsamGraph::Var& newest = g.vars[g.pose_var.back()];
  if (newest.col >= 0)
    for (int c = 0; c < 3; ++c) index_of[newest.col + c] = c;
  for (int s = 0; s < state->landmarkCount(); ++s) {
    const int col = g.vars[g.landmark_var[s]].col;
    for (int c = 0; c < 2; ++c) index_of[col + c] = SlamState::index(s) + c;
  }
  // 2. The marginal's entries at those indices.
  std::vector<int> index(S.rows(), -1);
  for (int i = 0; i < S.rows(); ++i) index[i] = index_of[columns[i]];
  auto P = state->cov();
  for (int i = 0; i < S.rows(); ++i)
    for (int j = 0; j < S.cols(); ++j)
      if (index[i] >= 0 && index[j] >= 0) P(index[i], index[j]) = S(i, j);
  state->symmetrize();
  return true;
}

}  // namespace ocslam::batch
