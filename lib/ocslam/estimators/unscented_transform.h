#pragma once
// The unscented transform as statistical linear regression (paper Section III).
//   Sigma points (25): X_0 = x_bar, X_i = x_bar +- [sqrt((n + kappa) P)]_i, with the lower
//   Cholesky factor; weights w_0 = kappa / (n + kappa), w_i = 1 / (2 (n + kappa)).
//   Regression (5)-(8): y_bar = sum w_i Y_i, P_yy, P_yx, and A = P_yx P_xx^-1 with the exact
//   input covariance.
// Angles among the regression points are unwrapped around the central point before the sums.
// Templated on the Eigen types so the constant-size filters use stack storage and the full-state
// UKF uses dynamic matrices with the same code.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <type_traits>
#include <vector>

#include "ocslam/core/angles.h"

namespace ocslam::estimators {

/// n + kappa of every transform (docs/conventions.md, "Unscented transforms"): 3.
constexpr double kUnscentedNPlusKappa = 3.0;

struct UnscentedWeights {
  double w0 = 0, wi = 0, scale = 0;  // scale = n + kappa
};

inline UnscentedWeights unscentedWeights(int n, double n_plus_kappa = kUnscentedNPlusKappa) {
  const double kappa = n_plus_kappa - n;
  return {kappa / n_plus_kappa, 1.0 / (2.0 * n_plus_kappa), n_plus_kappa};
}

/// Lower Cholesky factor of `cov`; if the factorisation fails, adds a multiple of the mean
/// diagonal (1e-12, then x10 each retry) until it succeeds. Returns the number of jitter
/// retries needed (0 normally).
template <class Mat>
int choleskyWithJitter(const Mat& cov, Mat* L) {
  Eigen::LLT<Mat> llt(cov);
  if (llt.info() == Eigen::Success) {
    *L = llt.matrixL();
    return 0;
  }
  const double mean_diag = std::max(cov.diagonal().cwiseAbs().mean(), 1e-300);
  double eps = 1e-12 * mean_diag;
  for (int retry = 1; retry <= 30; ++retry, eps *= 10.0) {
    Mat jittered = cov;
    jittered.diagonal().array() += eps;
    llt.compute(jittered);
    if (llt.info() == Eigen::Success) {
      *L = llt.matrixL();
      return retry;
    }
  }
  // Not positive definite even with jitter of the order of the matrix itself: fall back to the
  // diagonal so the caller can continue and report it.
  *L = cov.diagonal().cwiseAbs().cwiseSqrt().asDiagonal();
  return 31;
}

/// Sigma points as the columns of X (n x (2n+1)). Returns the jitter count of the factorisation.
template <class Vec, class Mat, class Points>
int drawSigmaPoints(const Vec& mean, const Mat& cov, const UnscentedWeights& w, Points* X) {
  const int n = static_cast<int>(mean.size());
  Mat L(n, n);
  const int jitter = choleskyWithJitter<Mat>(w.scale * cov, &L);
  X->resize(n, 2 * n + 1);
  X->col(0) = mean;
  for (int i = 0; i < n; ++i) {
    X->col(1 + i) = mean + L.col(i);
    X->col(1 + n + i) = mean - L.col(i);
  }
  return jitter;
}

/// Unwraps the rows r of Y with bit r set in `angle_rows` around column 0 (rows 0-31 only: the
/// mask has 32 bits, and angles sit at the robot's heading and the bearings, near the top).
template <class Points>
void unwrapAngleRows(unsigned angle_rows, Points* Y) {
  const int rows = std::min<int>(static_cast<int>(Y->rows()), 32);
  for (int r = 0; r < rows; ++r)
    if (angle_rows & (1u << r))
      for (int c = 1; c < Y->cols(); ++c) (*Y)(r, c) = core::unwrapNear((*Y)(r, c), (*Y)(r, 0));
}

namespace detail {

/// The weighted sums of (6)-(8) as matrix products: with dY = Y - y_bar 1^T, dX = X - x_bar 1^T
/// and W = diag(w_0, w_i, ...), P_yy = (dY W) dY^T and P_yx = (dY W) dX^T. For the constant-size
/// filters the operands are a few fixed-size rows; for the full-state UKF they are the n x (2n+1)
/// products that make it cubic, done by Eigen's blocked GEMM rather than 2n+1 outer products.
template <class PointsX, class PointsY, class VecY, class MatYY, class MatYX>
void regressionMomentsImpl(const PointsX& X, const PointsY& Y, const UnscentedWeights& w,
                           VecY* y_bar, MatYY* Pyy, MatYX* Pyx) {
  const Eigen::Index r = X.cols();
  *y_bar = w.w0 * Y.col(0);
  for (Eigen::Index i = 1; i < r; ++i) *y_bar += w.wi * Y.col(i);
  using PlainY = typename PointsY::PlainObject;
  PlainY dY = Y;
  dY.colwise() -= *y_bar;
  PlainY dYw = dY;
  dYw.col(0) *= w.w0;
  dYw.rightCols(r - 1) *= w.wi;
  // Bounded (stack) sizes: coefficient-wise products; unbounded: Eigen's GEMM.
  constexpr bool kSmall = PointsX::MaxColsAtCompileTime != Eigen::Dynamic;
  if constexpr (kSmall)
    *Pyy = dYw.lazyProduct(dY.transpose());
  else
    Pyy->noalias() = dYw * dY.transpose();
  if constexpr (!std::is_same_v<MatYX, std::nullptr_t>) {
    // The sigma points are symmetric about the central point.
    using PlainX = typename PointsX::PlainObject;
    PlainX dX = X;
    dX.colwise() -= X.col(0);
    if constexpr (kSmall)
      *Pyx = dYw.lazyProduct(dX.transpose());
    else
      Pyx->noalias() = dYw * dX.transpose();
  }
}

}  // namespace detail

/// Weighted sample mean, covariance and cross-covariance of regression points Y against sigma
/// points X (6)-(8).
template <class PointsX, class PointsY, class VecY, class MatYY, class MatYX>
void regressionMoments(const PointsX& X, const PointsY& Y, const UnscentedWeights& w, VecY* y_bar,
                       MatYY* Pyy, MatYX* Pyx) {
  detail::regressionMomentsImpl(X, Y, w, y_bar, Pyy, Pyx);
}

/// The same without the cross-covariance, for transforms that do not need P_yx.
template <class PointsX, class PointsY, class VecY, class MatYY>
void regressionMoments(const PointsX& X, const PointsY& Y, const UnscentedWeights& w, VecY* y_bar,
                       MatYY* Pyy) {
  detail::regressionMomentsImpl(X, Y, w, y_bar, Pyy, static_cast<std::nullptr_t*>(nullptr));
}

}  // namespace ocslam::estimators
