#include "ocslam/estimators/constant_size_ukf.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <stdexcept>

#include "ocslam/estimators/unscented_transform.h"

namespace ocslam::estimators {
namespace {

// Every transform of this filter is over a handful of dimensions (5, 6 or 7 inputs, 1 to 3
// outputs), so the sigma-point work is instantiated for the sizes that occur, with fixed-size
// Eigen types the compiler unrolls; Eigen::Dynamic (with the kMaxSigmaDim bound) serves any other.
template <int N>
struct Sigma {
  static constexpr int kMax = N == Eigen::Dynamic ? kMaxSigmaDim : N;
  static constexpr int kCols = N == Eigen::Dynamic ? Eigen::Dynamic : 2 * N + 1;
  using Vec = Eigen::Matrix<double, N, 1, 0, kMax, 1>;
  using Mat = Eigen::Matrix<double, N, N, 0, kMax, kMax>;
  using Points = Eigen::Matrix<double, N, kCols, 0, kMax, 2 * kMax + 1>;
  template <int M>
  using OutPoints =
      Eigen::Matrix<double, M, kCols, M == 1 ? Eigen::RowMajor : Eigen::ColMajor, M, 2 * kMax + 1>;
  template <int M>
  using OutVec = Eigen::Matrix<double, M, 1>;
  template <int M>
  using OutCov = Eigen::Matrix<double, M, M>;
  template <int M>
  using OutCross = Eigen::Matrix<double, M, N, M == 1 ? Eigen::RowMajor : Eigen::ColMajor, M, kMax>;
};

using Regression5 = Eigen::Matrix<double, Eigen::Dynamic, 5, 0, kMaxMeasurementDim, 5>;

/// A = P_yx P_xx^-1 with the exact input covariance (5): one LDLT of P_xx, then one vector solve
/// per output row (the same arithmetic as a matrix right-hand side, without the blocked solver's
/// set-up).
template <class Cross, class Mat>
Cross regressionMatrix(const Cross& Pyx, const Mat& Pxx) {
  const Eigen::LDLT<Mat> ldlt(Pxx);
  Cross A(Pyx.rows(), Pyx.cols());
  for (int r = 0; r < Pyx.rows(); ++r) A.row(r) = ldlt.solve(Pyx.row(r).transpose()).transpose();
  return A;
}

/// y_bar and P_yy of (6)-(7), summed point by point in the order regressionMoments uses.
template <int M, class PointsY>
void meanAndCovariance(const PointsY& Y, const UnscentedWeights& w,
                       Eigen::Matrix<double, M, 1>* y_bar, Eigen::Matrix<double, M, M>* Pyy) {
  const int r = static_cast<int>(Y.cols());
  Eigen::Matrix<double, M, 1> mean = w.w0 * Y.col(0);
  for (int i = 1; i < r; ++i) mean += w.wi * Y.col(i);
  Eigen::Matrix<double, M, M> P = Eigen::Matrix<double, M, M>::Zero();
  for (int i = 0; i < r; ++i) {
    const Eigen::Matrix<double, M, 1> d = Y.col(i) - mean;
    P.noalias() += ((i == 0 ? w.w0 : w.wi) * d) * d.transpose();
  }
  *y_bar = mean;
  *Pyy = P;
}

/// X with X L = B, L lower triangular (K x K): back substitution a column at a time.
template <int K, class MatB>
MatB solveRightLower(const MatB& B, const Eigen::Matrix<double, K, K>& L) {
  MatB X = B;
  for (int c = K - 1; c >= 0; --c) {
    for (int r = c + 1; r < K; ++r) X.col(c) -= L(r, c) * X.col(r);
    X.col(c) /= L(c, c);
  }
  return X;
}

/// f = MotionModel::propagate written out (10) into column `col` of Y: the pose x moved by the
/// body increment `inc`, with c and sn the cosine and sine of x's heading (so that sigma points
/// sharing a control or a heading compute them once).
template <class Pose, class PointsY>
void processImage(const Pose& x, const core::BodyIncrement& inc, double c, double sn, int col,
                  PointsY* Y) {
  (*Y)(0, col) = x(0) + c * inc.d.x() - sn * inc.d.y();
  (*Y)(1, col) = x(1) + sn * inc.d.x() + c * inc.d.y();
  (*Y)(2, col) = core::wrapAngle(x(2) + inc.dphi);
}

/// (31) [Phi_R G_R] = P_yx P_xx^-1 of sigma points drawn blockwise, L = blkdiag(LR, LQ) over
/// n = 3 + n_o inputs. With X_{+-j} = x_bar +- L_j and w_i = 1 / (2 (n + kappa)),
/// P_yx = w_i D L^T with D_j = Y_{+j} - Y_{-j}, and P_xx = L L^T / (n + kappa), so
/// P_yx P_xx^-1 = D L^-1 / 2; L being block diagonal, Phi_R = D_R LR^-1 / 2 (G_R is unused).
template <class PointsY>
Eigen::Matrix3d blockwiseRobotJacobian(const PointsY& Y, int n, const Eigen::Matrix3d& LR) {
  Eigen::Matrix3d D;
  for (int j = 0; j < 3; ++j) D.col(j) = 0.5 * (Y.col(1 + j) - Y.col(1 + n + j));
  return solveRightLower<3>(D, LR);
}

/// The propagation's result: x_R = y_bar (14), heading wrapped, and P_RR = P_yy (34)
/// (= Phi P Phi^T + G Q G^T + P_ee).
PropagationLinearization propagationResult(const Eigen::Matrix3d& Phi_R,
                                           const Eigen::Vector3d& y_bar,
                                           const Eigen::Matrix3d& Pyy) {
  PropagationLinearization lin;
  lin.Phi_R = Phi_R;
  lin.x_R = y_bar;
  lin.x_R(2) = core::wrapAngle(lin.x_R(2));
  lin.P_RR = Pyy;
  return lin;
}

}  // namespace

Regression5 constrainedRegression(const Regression5& Pzx, const Eigen::Matrix<double, 5, 5>& Pxx,
                                  const Eigen::Matrix<double, 5, 3>& U) {
  // (64) L = [I 0] (I_5 - U (U^T U)^-1 U^T): its rows span the left nullspace of U. The solves
  // are done a column at a time on fixed-size vectors (the same LDLT arithmetic as a matrix
  // right-hand side, without the blocked solver).
  const Eigen::LDLT<Eigen::Matrix3d> utu(U.transpose() * U);
  Eigen::Matrix<double, 3, 5> UtU_inv_Ut;
  for (int c = 0; c < 5; ++c) UtU_inv_Ut.col(c) = utu.solve(Eigen::Vector3d(U.row(c).transpose()));
  const Eigen::Matrix<double, 5, 5> proj = Eigen::Matrix<double, 5, 5>::Identity() - U * UtU_inv_Ut;
  const Eigen::Matrix<double, 2, 5> L = proj.topRows<2>();
  // (63) A_1 = P_zx L^T (L P_xx L^T)^-1 L
  const Eigen::LDLT<Eigen::Matrix2d> lpl(L * Pxx * L.transpose());
  Regression5 A1(Pzx.rows(), 5);
  for (int r = 0; r < Pzx.rows(); ++r) {
    const Eigen::Vector2d LPzx = L * Pzx.row(r).transpose();  // row r of P_zx L^T, transposed
    A1.row(r) = lpl.solve(LPzx).transpose() * L;
  }
  return A1;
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
  N_L_.reserve(state_.ids().capacity());
}

template <int NO>
PropagationLinearization ConstantSizeUkf::propagationFast(const ControlVec& o, double dt,
                                                          const UnscentedWeights& w,
                                                          const Eigen::Matrix3d& LR,
                                                          const Eigen::Matrix<double, NO, NO>& LQ) {
  constexpr int N = 3 + NO, R = 2 * N + 1;
  // The sigma points X_0 = [x_R; o], X_{+-j} = X_0 +- L_j (columns 1 + j and 1 + N + j, as
  // drawSigmaPoints orders them) through f = MotionModel::propagate written out: the pose points
  // (j < 3) keep the control, so share one increment; the control points keep the pose, so share
  // one cos/sin. The points and their images are those of the generic transform.
  const core::Pose2 xr = state_.robot();
  const core::BodyIncrement inc0 = motion_->increment(o, dt);
  const double c0 = std::cos(xr(2)), s0 = std::sin(xr(2));
  Eigen::Matrix<double, 3, R> Y;
  processImage(xr, inc0, c0, s0, 0, &Y);
  for (int j = 0; j < 3; ++j)
    for (int sign = 0; sign < 2; ++sign) {
      const core::Pose2 x = sign == 0 ? core::Pose2(xr + LR.col(j)) : core::Pose2(xr - LR.col(j));
      const bool same = x(2) == xr(2);
      processImage(x, inc0, same ? c0 : std::cos(x(2)), same ? s0 : std::sin(x(2)),
                   1 + j + sign * N, &Y);
    }
  for (int j = 0; j < NO; ++j)
    for (int sign = 0; sign < 2; ++sign) {
      const ControlVec oj = sign == 0 ? ControlVec(o + LQ.col(j)) : ControlVec(o - LQ.col(j));
      processImage(xr, motion_->increment(oj, dt), c0, s0, 4 + j + sign * N, &Y);
    }
  unwrapAngleRows(1u << 2, &Y);
  Eigen::Vector3d y_bar;
  Eigen::Matrix3d Pyy;
  meanAndCovariance<3>(Y, w, &y_bar, &Pyy);
  return propagationResult(blockwiseRobotJacobian(Y, N, LR), y_bar, Pyy);
}

template <int NO>
PropagationLinearization ConstantSizeUkf::propagationTransform(const ControlVec& o,
                                                               const ControlCov& Q, double dt) {
  constexpr int N = NO == Eigen::Dynamic ? Eigen::Dynamic : 3 + NO;
  using T = Sigma<N>;
  using QMat = typename Sigma<NO>::Mat;
  const int no = static_cast<int>(o.size()), n = 3 + no;
  const UnscentedWeights w = unscentedWeights(n);
  // Sigma points (25) from the lower factor of (n + kappa) P_xx. P_xx = blkdiag(P_RR, Q) (29), so
  // its factor is blkdiag(chol((n + kappa) P_RR), chol((n + kappa) Q)), what one factorisation
  // of the whole matrix computes. If either block needs jitter, the whole matrix is factored
  // with jitter, as drawSigmaPoints does.
  Eigen::Matrix3d LR;
  QMat LQ(no, no);
  const bool blockwise =
      choleskyWithJitter<Eigen::Matrix3d>(w.scale * state_.robotCov(), &LR) == 0 &&
      choleskyWithJitter<QMat>(w.scale * QMat(Q), &LQ) == 0;
  if constexpr (NO != Eigen::Dynamic) {
    if (blockwise) return propagationFast<NO>(o, dt, w, LR, LQ);
  }
  // (29) mean [x_R; o_m], covariance blkdiag(P_RR, Q)
  typename T::Vec mean(n);
  mean << state_.robot(), o;
  typename T::Mat Pxx = T::Mat::Zero(n, n);
  Pxx.template topLeftCorner<3, 3>() = state_.robotCov();
  Pxx.bottomRightCorner(no, no) = Q;
  typename T::Mat L = T::Mat::Zero(n, n);
  if (blockwise) {
    L.template topLeftCorner<3, 3>() = LR;
    L.bottomRightCorner(no, no) = LQ;
  } else if (choleskyWithJitter<typename T::Mat>(w.scale * Pxx, &L) > 0) {
    ++counters_.cholesky_jitters;
  }
  typename T::Points X(n, 2 * n + 1);
  X.col(0) = mean;
  for (int i = 0; i < n; ++i) {
    X.col(1 + i) = mean + L.col(i);
    X.col(1 + n + i) = mean - L.col(i);
  }
  // Regression points through the process model (10), f = MotionModel::propagate written out
  // so that what the sigma points share is computed once: the points that perturb only the
  // control keep the mean heading (one cos/sin), those that perturb only the pose keep the mean
  // control (one increment). Equal inputs are detected exactly, so the points are unchanged.
  typename T::template OutPoints<3> Y(3, X.cols());
  const auto x0 = X.col(0);
  const core::BodyIncrement inc0 = motion_->increment(ControlVec(x0.tail(no)), dt);
  const double c0 = std::cos(x0(2)), s0 = std::sin(x0(2));
  for (int i = 0; i < X.cols(); ++i) {
    const auto xi = X.col(i);
    const bool same_control = (xi.tail(no).array() == x0.tail(no).array()).all();
    const core::BodyIncrement inc =
        same_control ? inc0 : motion_->increment(ControlVec(xi.tail(no)), dt);
    const bool same_heading = xi(2) == x0(2);
    const double c = same_heading ? c0 : std::cos(xi(2)), sn = same_heading ? s0 : std::sin(xi(2));
    processImage(xi, inc, c, sn, i, &Y);
  }
  unwrapAngleRows(1u << 2, &Y);
  typename T::template OutVec<3> y_bar;
  typename T::template OutCov<3> Pyy;
  if (blockwise) {
    regressionMoments(X, Y, w, &y_bar, &Pyy);
    return propagationResult(blockwiseRobotJacobian(Y, n, LR), y_bar, Pyy);
  }
  typename T::template OutCross<3> Pyx;
  regressionMoments(X, Y, w, &y_bar, &Pyy, &Pyx);
  const typename T::template OutCross<3> A = regressionMatrix(Pyx, Pxx);  // (31)
  return propagationResult(A.template leftCols<3>(), y_bar, Pyy);
}

PropagationLinearization ConstantSizeUkf::linearizePropagation(const ControlVec& o,
                                                               const ControlCov& Q, double dt) {
  switch (o.size()) {
    case 2:
      return propagationTransform<2>(o, Q, dt);
    case 3:
      return propagationTransform<3>(o, Q, dt);
    default:
      return propagationTransform<Eigen::Dynamic>(o, Q, dt);
  }
}

void ConstantSizeUkf::afterPropagation(const PropagationLinearization& lin) {
  if (nullspace_ready_) Pi_ = lin.Phi_R * Pi_;  // (60), (65): Phi_R,k ... Phi_R,ko N_R
}

template <int M>
UpdateLinearization ConstantSizeUkf::updateTransform(int slot, const core::Observation& obs) {
  using T = Sigma<5>;
  const int li = SlamState::index(slot);
  const auto P = state_.cov();
  // (38) mean [x_R; p_Lj] and its 5 x 5 covariance block
  T::Vec mean;
  mean << state_.robot(), state_.landmark(slot);
  T::Mat Pxx;
  Pxx.topLeftCorner<3, 3>() = P.topLeftCorner<3, 3>();
  Pxx.topRightCorner<3, 2>() = P.block<3, 2>(0, li);
  Pxx.bottomLeftCorner<2, 3>() = P.block<2, 3>(li, 0);
  Pxx.bottomRightCorner<2, 2>() = P.block<2, 2>(li, li);
  const UnscentedWeights w = unscentedWeights(5);
  T::Mat L;  // sigma points (25), as drawSigmaPoints draws them
  const int jitter = choleskyWithJitter<T::Mat>(w.scale * Pxx, &L);
  if (jitter > 0) ++counters_.cholesky_jitters;
  T::Points X;
  X.col(0) = mean;
  for (int i = 0; i < 5; ++i) {
    X.col(1 + i) = mean + L.col(i);
    X.col(6 + i) = mean - L.col(i);
  }
  // h = MeasurementModel::predict written out: the points that perturb only the landmark keep
  // the mean heading, whose rotation is computed once (equal headings are detected exactly).
  typename T::template OutPoints<M> Z;
  const Eigen::Matrix2d C0 = core::rotation(X(2, 0));
  for (int i = 0; i < X.cols(); ++i) {
    const auto xi = X.col(i);
    const Eigen::Matrix2d C = xi(2) == X(2, 0) ? C0 : core::rotation(xi(2));
    const Eigen::Vector2d r = C.transpose() * (xi.segment<2>(3) - xi.head<2>());
    Z.col(i) = measurement_->fromRelative(r);
  }
  unsigned angle_rows = 0;
  for (int r = 0; r < M; ++r)
    if (measurement_->isAngle(r)) angle_rows |= 1u << r;
  unwrapAngleRows(angle_rows, &Z);
  typename T::template OutVec<M> z_bar;
  typename T::template OutCov<M> Pzz;
  typename T::template OutCross<M> Pzx, D;
  const bool constrained =
      policy_ == RegressionPolicy::kObservabilityConstrained && nullspace_ready_;
  if (jitter == 0 && !constrained) {
    // As in the propagation: with D_j = Z_{+j} - Z_{-j}, P_zx = w_i D L^T and
    // A_1 = P_zx P_xx^-1 = D L^-1 / 2 (39).
    meanAndCovariance<M>(Z, w, &z_bar, &Pzz);
    D = Z.template middleCols<5>(1) - Z.template middleCols<5>(6);
    if (constrained) Pzx = w.wi * D * L.transpose();
  } else {
    regressionMoments(X, Z, w, &z_bar, &Pzz, &Pzx);
  }
  Regression5 A1;
  if (constrained) {
    Eigen::Matrix<double, 5, 3> U;  // (65) U = Phi'_{k-1} ... Phi'_ko N_j
    U.topRows<3>() = Pi_;
    U.bottomRows<2>() = N_L_[slot];
    A1 = constrainedRegression(Regression5(Pzx), Pxx, U);  // (63)
  } else if (jitter == 0) {
    A1 = solveRightLower<5>(typename T::template OutCross<M>(0.5 * D), L);  // (39)
  } else {
    A1 = regressionMatrix(Pzx, Pxx);  // (39)
  }
  UpdateLinearization lin;
  lin.z_hat = z_bar;
  for (int r = 0; r < M; ++r)
    if (angle_rows & (1u << r)) lin.z_hat(r) = core::wrapAngle(lin.z_hat(r));
  lin.H_R = A1.leftCols<3>();
  lin.H_L = A1.rightCols<2>();
  lin.S = MeasCov(Pzz) + obs.R;  // (21)
  return lin;
}

UpdateLinearization ConstantSizeUkf::linearizeUpdate(int slot, const core::Observation& obs) {
  if (measurement_->dim() == 1) return updateTransform<1>(slot, obs);
  return updateTransform<2>(slot, obs);
}

InitializationLinearization ConstantSizeUkf::linearizeInitialization(const core::Observation& obs) {
  const core::MeasurementModel& model = initializationModel();  // range-bearing if delayed
  if (model.dim() != 2)  // an invertible model of the plane measures two numbers
    throw std::logic_error(name() + ": an initialising measurement must be 2-D");
  using T = Sigma<5>;
  constexpr int m = 2;
  // (45) mean [x_R; z], covariance blkdiag(P_RR, R)
  T::Vec mean;
  mean << state_.robot(), obs.z;
  T::Mat Pxx = T::Mat::Zero();
  Pxx.topLeftCorner<3, 3>() = state_.robotCov();
  Pxx.bottomRightCorner<m, m>() = obs.R;
  const UnscentedWeights w = unscentedWeights(5);
  T::Points X;
  if (drawSigmaPoints(mean, Pxx, w, &X) > 0) ++counters_.cholesky_jitters;
  T::OutPoints<2> Y;
  for (int i = 0; i < X.cols(); ++i)
    Y.col(i) = model.inverse(X.col(i).head<3>(), X.col(i).tail<m>());  // (42)
  T::OutVec<2> y_bar;
  T::OutCov<2> Pyy;
  T::OutCross<2> Pyx;
  regressionMoments(X, Y, w, &y_bar, &Pyy, &Pyx);
  const T::OutCross<2> A = regressionMatrix(Pyx, Pxx);  // (47) [A_x A_z]
  InitializationLinearization lin;
  lin.p_L = y_bar;  // (46)
  lin.A_x = A.leftCols<3>();
  lin.P_LL = Pyy;  // (51)
  const Eigen::Matrix2d A_z = A.rightCols<m>();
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
