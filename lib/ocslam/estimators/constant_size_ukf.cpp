#include "ocslam/estimators/constant_size_ukf.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <stdexcept>

#include "ocslam/estimators/unscented_transform.h"

namespace ocslam::estimators {
namespace {

using Points = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxSigmaDim,
                             2 * kMaxSigmaDim + 1>;
using OutPoints = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 2 * kMaxSigmaDim + 1>;
using OutVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;
using OutCov = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;
using OutCross = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, kMaxSigmaDim>;
using Regression5 = Eigen::Matrix<double, Eigen::Dynamic, 5, 0, kMaxMeasurementDim, 5>;

/// A = P_yx P_xx^-1 with the exact input covariance (5).
OutCross regressionMatrix(const OutCross& Pyx, const SigmaMat& Pxx) {
  const Eigen::LDLT<SigmaMat> ldlt(Pxx);
  return ldlt.solve(Pyx.transpose()).transpose();
}

}  // namespace

Regression5 constrainedRegression(const Regression5& Pzx, const Eigen::Matrix<double, 5, 5>& Pxx,
                                  const Eigen::Matrix<double, 5, 3>& U) {
  // (64) L = [I 0] (I_5 - U (U^T U)^-1 U^T): its rows span the left nullspace of U.
  const Eigen::Matrix<double, 5, 5> proj =
      Eigen::Matrix<double, 5, 5>::Identity() -
      U * (U.transpose() * U).ldlt().solve(U.transpose());
  const Eigen::Matrix<double, 2, 5> L = proj.topRows<2>();
  // (63) A_1 = P_zx L^T (L P_xx L^T)^-1 L
  const Eigen::Matrix2d LPL = L * Pxx * L.transpose();
  const MeasJacLandmark PzxLt = Pzx * L.transpose();  // m x 2
  return (LPL.ldlt().solve(PzxLt.transpose())).transpose() * L;
}

ConstantSizeUkf::ConstantSizeUkf(RegressionPolicy policy, EstimatorOptions options)
    : LandmarkFilter(options), policy_(policy) {}

std::string ConstantSizeUkf::name() const {
  return policy_ == RegressionPolicy::kStandard ? "std-ukf" : "oc-ukf";
}

void ConstantSizeUkf::reset(const core::Recording& recording) {
  LandmarkFilter::reset(recording);
  nullspace_ready_ = false;
  Pi_.setIdentity();
  N_L_.clear();
}

PropagationLinearization ConstantSizeUkf::linearizePropagation(const ControlVec& o,
                                                               const ControlCov& Q, double dt,
                                                               const std::vector<int>&) {
  const int no = static_cast<int>(o.size()), n = 3 + no;
  // (29) mean [x_R; o_m], covariance blkdiag(P_RR, Q)
  SigmaVec mean(n);
  mean << state_.robot(), o;
  SigmaMat Pxx = SigmaMat::Zero(n, n);
  Pxx.topLeftCorner<3, 3>() = state_.robotCov();
  Pxx.bottomRightCorner(no, no) = Q;
  const UnscentedWeights w = unscentedWeights(n);
  Points X;
  if (drawSigmaPoints(mean, Pxx, w, &X) > 0) ++counters_.cholesky_jitters;
  // Regression points through the process model (10).
  OutPoints Y(3, X.cols());
  for (int i = 0; i < X.cols(); ++i)
    Y.col(i) = motion_->propagate(X.col(i).head<3>(), X.col(i).tail(no), dt);
  unwrapAngleRows(1u << 2, &Y);
  OutVec y_bar;
  OutCov Pyy;
  OutCross Pyx;
  regressionMoments(X, Y, w, &y_bar, &Pyy, &Pyx);
  const OutCross A = regressionMatrix(Pyx, Pxx);  // (31) [Phi_R G_R]
  PropagationLinearization lin;
  lin.x_R = y_bar;  // (14)
  lin.x_R(2) = core::wrapAngle(lin.x_R(2));
  lin.Phi_R = A.leftCols<3>();
  lin.P_RR = Pyy;  // (34): = Phi P Phi^T + G Q G^T + P_ee
  return lin;
}

void ConstantSizeUkf::afterPropagation(const PropagationLinearization& lin) {
  if (nullspace_ready_) Pi_ = lin.Phi_R * Pi_;  // (60), (65): Phi_R,k ... Phi_R,ko N_R
}

UpdateLinearization ConstantSizeUkf::linearizeUpdate(int slot, const core::Observation& obs) {
  const int li = SlamState::index(slot);
  const auto P = state_.cov();
  // (38) mean [x_R; p_Lj] and its 5 x 5 covariance block
  SigmaVec mean(5);
  mean << state_.robot(), state_.landmark(slot);
  SigmaMat Pxx(5, 5);
  Pxx.topLeftCorner<3, 3>() = P.topLeftCorner<3, 3>();
  Pxx.topRightCorner<3, 2>() = P.block<3, 2>(0, li);
  Pxx.bottomLeftCorner<2, 3>() = P.block<2, 3>(li, 0);
  Pxx.bottomRightCorner<2, 2>() = P.block<2, 2>(li, li);
  const UnscentedWeights w = unscentedWeights(5);
  Points X;
  if (drawSigmaPoints(mean, Pxx, w, &X) > 0) ++counters_.cholesky_jitters;
  const int m = measurement_->dim();
  OutPoints Z(m, X.cols());
  for (int i = 0; i < X.cols(); ++i)
    Z.col(i) = measurement_->predict(X.col(i).head<3>(), X.col(i).segment<2>(3));
  unsigned angle_rows = 0;
  for (int r = 0; r < m; ++r)
    if (measurement_->isAngle(r)) angle_rows |= 1u << r;
  unwrapAngleRows(angle_rows, &Z);
  OutVec z_bar;
  OutCov Pzz;
  OutCross Pzx;
  regressionMoments(X, Z, w, &z_bar, &Pzz, &Pzx);

  Regression5 A1;
  if (policy_ == RegressionPolicy::kObservabilityConstrained && nullspace_ready_) {
    Eigen::Matrix<double, 5, 3> U;  // (65) U = Phi'_{k-1} ... Phi'_ko N_j
    U.topRows<3>() = Pi_;
    U.bottomRows<2>() = N_L_[slot];
    A1 = constrainedRegression(Regression5(Pzx), Eigen::Matrix<double, 5, 5>(Pxx), U);  // (63)
  } else {
    A1 = regressionMatrix(Pzx, Pxx);  // (39)
  }
  UpdateLinearization lin;
  lin.z_hat = z_bar;
  for (int r = 0; r < m; ++r)
    if (angle_rows & (1u << r)) lin.z_hat(r) = core::wrapAngle(lin.z_hat(r));
  lin.H_R = A1.leftCols<3>();
  lin.H_L = A1.rightCols<2>();
  lin.S = Pzz + obs.R;  // (21)
  return lin;
}

InitializationLinearization ConstantSizeUkf::linearizeInitialization(const core::Observation& obs) {
  if (!measurement_->invertible())
    throw std::logic_error(name() + ": the measurement model cannot initialise a landmark");
  const int m = measurement_->dim(), n = 3 + m;
  // (45) mean [x_R; z], covariance blkdiag(P_RR, R)
  SigmaVec mean(n);
  mean << state_.robot(), obs.z;
  SigmaMat Pxx = SigmaMat::Zero(n, n);
  Pxx.topLeftCorner<3, 3>() = state_.robotCov();
  Pxx.bottomRightCorner(m, m) = obs.R;
  const UnscentedWeights w = unscentedWeights(n);
  Points X;
  if (drawSigmaPoints(mean, Pxx, w, &X) > 0) ++counters_.cholesky_jitters;
  OutPoints Y(2, X.cols());
  for (int i = 0; i < X.cols(); ++i)
    Y.col(i) = measurement_->inverse(X.col(i).head<3>(), X.col(i).tail(m));  // (42)
  OutVec y_bar;
  OutCov Pyy;
  OutCross Pyx;
  regressionMoments(X, Y, w, &y_bar, &Pyy, &Pyx);
  const OutCross A = regressionMatrix(Pyx, Pxx);  // (47) [A_x A_z]
  InitializationLinearization lin;
  lin.p_L = y_bar;  // (46)
  lin.A_x = A.leftCols<3>();
  lin.P_LL = Pyy;  // (51)
  const Eigen::Matrix2d A_z = A.rightCols(m);
  const Eigen::Matrix2d A_z_inv = A_z.inverse();
  lin.H_R = -A_z_inv * lin.A_x;  // (53)
  lin.H_L = A_z_inv;
  return lin;
}

void ConstantSizeUkf::afterInitialization(int slot, const InitializationLinearization& lin) {
  if (static_cast<int>(N_L_.size()) <= slot)
    N_L_.resize(slot + 1, Eigen::Matrix<double, 2, 3>::Zero());
  if (!nullspace_ready_) {
    // (57) N spans null([H_R H_L]) of the first landmark: the last three right singular vectors.
    Eigen::Matrix<double, 2, 5> H;
    H << lin.H_R, lin.H_L;
    const Eigen::JacobiSVD<Eigen::Matrix<double, 2, 5>> svd(H, Eigen::ComputeFullV);
    const Eigen::Matrix<double, 5, 3> N = svd.matrixV().rightCols<3>();
    Pi_ = N.topRows<3>();
    N_L_[slot] = N.bottomRows<2>();
    nullspace_ready_ = true;
    return;
  }
  // (60) N_Lj = -H_Lj^-1 H_Rj Phi_R,k-1 ... Phi_R,ko N_R
  N_L_[slot] = -Eigen::Matrix2d(lin.H_L).inverse() * lin.H_R * Pi_;
}

}  // namespace ocslam::estimators
