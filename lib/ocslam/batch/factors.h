#pragma once
// The Ceres factors of the planar landmark-SLAM problem (docs/map.md, "Factors"), shared by the
// batch MAP solver (map_problem.cpp) and the incremental smoother (batch/isam_like.cpp).
// Internal: it includes Ceres, a private dependency of the library, so only the library's own
// .cpp files include it.

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ocslam/core/angles.h"
#include "ocslam/core/motion_model.h"
#include "ocslam/core/pose2.h"
#include "ocslam/core/recording.h"
#include "ocslam/core/se2.h"
#include "ocslam/models/range_bearing_model.h"

namespace ocslam::batch {
// ---------------------------------------------------------------------------------------------
// The pose manifold: x = [x, y, phi] with phi kept in (-pi, pi].

/// Plus(x, delta) = [x + dx, y + dy, wrap(phi + dphi)]; Minus(y, x) = [y - x with the heading
/// difference wrapped], so that a heading never drifts out of range and no step crosses +-pi.
struct PlanarPosePlusMinus {
  template <typename T>
  bool Plus(const T* x, const T* delta, T* x_plus_delta) const {
    x_plus_delta[0] = x[0] + delta[0];
    x_plus_delta[1] = x[1] + delta[1];
    x_plus_delta[2] = core::wrapAngle(x[2] + delta[2]);
    return true;
  }
  template <typename T>
  bool Minus(const T* y, const T* x, T* y_minus_x) const {
    y_minus_x[0] = y[0] - x[0];
    y_minus_x[1] = y[1] - x[1];
    y_minus_x[2] = core::wrapAngle(y[2] - x[2]);
    return true;
  }
};
using PlanarPoseManifold = ceres::AutoDiffManifold<PlanarPosePlusMinus, 3, 3>;

/// The pose x = [x, y, phi] (a parameter block) as the transform T_G_R from its robot frame to
/// the global frame.
template <typename T>
core::Se2<T> globalFromRobot(const T* x) {
  return core::Se2<T>(x[2], Eigen::Matrix<T, 2, 1>(x[0], x[1]));
}

// ---------------------------------------------------------------------------------------------
// Factors. Each takes its measurement and the upper-triangular whitening W with
// W^T W = Sigma^-1, and returns W (prediction - measurement) with every angle wrapped.

/// Odometry from pose i to pose j = i + 1 (the paper's (10)): the pose increment
/// e = [C(phi_i)^T (p_j - p_i) - d(o); wrap(phi_j - phi_i - dphi(o))] against the motion model's
/// increment of the measured control o, whitened in the eigenbasis of its covariance
/// Sigma = D Q D^T = V diag(lambda) V^T: r_n = (V^T e)_n / sigma_n with sigma_n = sqrt(lambda_n),
/// or, for a direction no control noise reaches (lambda_n below lateral_sigma^2: the unicycle's
/// and the car's lateral motion), sigma_n = the shared stiff sigma of the current stage.
struct OdometryFactor {
  OdometryFactor(const core::BodyIncrement& increment, const Eigen::Matrix3d& V,
                 const Eigen::Vector3d& lambda, double degenerate_below, const double* stiff)
      : d_(increment.d), dphi_(increment.dphi), V_(V), stiff_sigma_(stiff) {
    for (int n = 0; n < 3; ++n) {
      degenerate_[n] = !(lambda(n) >= degenerate_below * degenerate_below);
      sigma_(n) = degenerate_[n] ? 0.0 : std::sqrt(lambda(n));
    }
  }

  bool degenerate() const { return degenerate_[0] || degenerate_[1] || degenerate_[2]; }

  template <typename T>
  bool operator()(const T* x_i, const T* x_j, T* residual) const {
    // Pose j's position in pose i's frame: T_G_i^-1 p_j = C(phi_i)^T (p_j - p_i).
    const Eigen::Matrix<T, 2, 1> d_hat =
        globalFromRobot(x_i).inverseTimes(Eigen::Matrix<T, 2, 1>(x_j[0], x_j[1]));
    Eigen::Matrix<T, 3, 1> e;
    e << d_hat(0) - T(d_(0)), d_hat(1) - T(d_(1)), core::wrapAngle(x_j[2] - x_i[2] - T(dphi_));
    const Eigen::Matrix<T, 3, 1> e_eig = V_.transpose().cast<T>() * e;
    for (int n = 0; n < 3; ++n)
      residual[n] = e_eig(n) / T(degenerate_[n] ? *stiff_sigma_ : sigma_(n));
    return true;
  }

 private:
  Eigen::Vector2d d_;
  double dphi_;
  Eigen::Matrix3d V_;
  Eigen::Vector3d sigma_;
  bool degenerate_[3];
  const double* stiff_sigma_;  ///< owned by solveMap, changed between continuation stages
};

/// Range-bearing observation (the paper's (17)): h(r) = [|r|, atan2(r_y, r_x)],
/// r = C(phi)^T (p_L - p_R), bearing residual wrapped.
struct RangeBearingFactor {
  RangeBearingFactor(const Eigen::Vector2d& z, const Eigen::Matrix2d& W) : z_(z), W_(W) {}

  template <typename T>
  bool operator()(const T* x_R, const T* p_L, T* residual) const {
    using std::atan2;
    using std::sqrt;
    const Eigen::Matrix<T, 2, 1> r =  // T_G_R^-1 p_L
        globalFromRobot(x_R).inverseTimes(Eigen::Matrix<T, 2, 1>(p_L[0], p_L[1]));
    Eigen::Matrix<T, 2, 1> e;
    e << sqrt(r.squaredNorm()) - T(z_(0)), core::wrapAngle(atan2(r(1), r(0)) - T(z_(1)));
    Eigen::Map<Eigen::Matrix<T, 2, 1>> out(residual);
    out = W_.cast<T>() * e;
    return true;
  }

 private:
  Eigen::Vector2d z_;
  Eigen::Matrix2d W_;
};

/// Relative-position observation (the Victoria Park graph's LANDMARK records): h(r) = r.
struct CartesianFactor {
  CartesianFactor(const Eigen::Vector2d& z, const Eigen::Matrix2d& W) : z_(z), W_(W) {}

  template <typename T>
  bool operator()(const T* x_R, const T* p_L, T* residual) const {
    const Eigen::Matrix<T, 2, 1> r =  // T_G_R^-1 p_L
        globalFromRobot(x_R).inverseTimes(Eigen::Matrix<T, 2, 1>(p_L[0], p_L[1]));
    Eigen::Map<Eigen::Matrix<T, 2, 1>> out(residual);
    out = W_.cast<T>() * (r - z_.cast<T>());
    return true;
  }

 private:
  Eigen::Vector2d z_;
  Eigen::Matrix2d W_;
};

/// A KNOWN landmark (blueprint corner): (p_L - p_known) / sigma per axis.
struct KnownLandmarkPrior {
  KnownLandmarkPrior(const Eigen::Vector2d& p, double sigma) : p_(p), sigma_(sigma) {}

  template <typename T>
  bool operator()(const T* p_L, T* residual) const {
    residual[0] = (p_L[0] - T(p_(0))) / T(sigma_);
    residual[1] = (p_L[1] - T(p_(1))) / T(sigma_);
    return true;
  }

 private:
  Eigen::Vector2d p_;
  double sigma_;
};

/// The START prior on pose 0: W [x - x0; y - y0; wrap(phi - phi0)].
struct StartPrior {
  StartPrior(const core::Pose2& x0, const Eigen::Matrix3d& W) : x0_(x0), W_(W) {}

  template <typename T>
  bool operator()(const T* x, T* residual) const {
    Eigen::Matrix<T, 3, 1> e;
    e << x[0] - T(x0_(0)), x[1] - T(x0_(1)), core::wrapAngle(x[2] - T(x0_(2)));
    Eigen::Map<Eigen::Matrix<T, 3, 1>> out(residual);
    out = W_.cast<T>() * e;
    return true;
  }

 private:
  core::Pose2 x0_;
  Eigen::Matrix3d W_;
};

/// The odometry factor of one propagation: control o (covariance Q) held for dt, whitened in the
/// eigenbasis of D Q D^T (see OdometryFactor). Throws std::invalid_argument if that covariance
/// is not finite (message: `what` + " is not finite"). `stiff` is the stiff sigma the factor reads
/// at every evaluation.
inline OdometryFactor* makeOdometryFactor(const core::MotionModel& motion, const ControlVec& o,
                                          const ControlCov& Q, double dt, double lateral_sigma,
                                          const double* stiff, const std::string& what) {
  const ControlJac D = motion.incrementJacobian(o, dt);
  const Eigen::Matrix3d Sigma = D * Q * D.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (Sigma + Sigma.transpose()));
  if (!Sigma.allFinite() || eig.info() != Eigen::Success)
    throw std::invalid_argument(what + " is not finite");
  return new OdometryFactor(motion.increment(o, dt), eig.eigenvectors(), eig.eigenvalues(),
                            lateral_sigma, stiff);
}

// ---------------------------------------------------------------------------------------------
// Whitening.

/// W upper triangular with W^T W = Sigma^-1 (Sigma positive definite): W = L^T for the Cholesky
/// factor L L^T of Sigma^-1. Throws std::invalid_argument otherwise.
template <int N>
Eigen::Matrix<double, N, N> sqrtInformation(const Eigen::Matrix<double, N, N>& Sigma,
                                            const char* what) {
  const Eigen::LLT<Eigen::Matrix<double, N, N>> llt(Sigma.inverse());
  if (!Sigma.allFinite() || llt.info() != Eigen::Success)
    throw std::invalid_argument(std::string("batch MAP: ") + what +
                                " covariance is not positive definite");
  return llt.matrixU();
}

// ---------------------------------------------------------------------------------------------

enum class MeasurementKind { kRangeBearing, kCartesian };

inline MeasurementKind measurementKind(const core::Recording& rec) {
  if (dynamic_cast<const models::RangeBearingModel*>(rec.measurement.get()))
    return MeasurementKind::kRangeBearing;
  if (dynamic_cast<const models::CartesianModel*>(rec.measurement.get()))
    return MeasurementKind::kCartesian;
  throw std::invalid_argument("batch MAP: measurement model '" +
                              (rec.measurement ? rec.measurement->name() : std::string("none")) +
                              "' is not supported (range-bearing or cartesian)");
}

/// True if START's covariance is tiny (largest sigma below tiny_sigma) or not positive
/// definite: then pose 0 is held at START instead of a near-singular prior (Gauge::kAuto).
inline bool startIsTiny(const core::Recording& rec, double tiny_sigma) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(rec.start_cov);
  if (!rec.start_cov.allFinite() || eig.info() != Eigen::Success) return true;
  const Eigen::Vector3d lambda = eig.eigenvalues();
  return lambda.minCoeff() <= 0.0 || std::sqrt(lambda.maxCoeff()) < tiny_sigma;
}

}  // namespace ocslam::batch
