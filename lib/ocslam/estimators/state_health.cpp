#include "ocslam/estimators/state_health.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>

namespace ocslam::estimators {

std::optional<std::string> checkStateHealth(const SlamState& state, bool full) {
  const auto Prr = state.robotCov();
  if (!state.robot().allFinite()) return std::string("robot estimate is not finite");
  if (!Prr.allFinite()) return std::string("robot covariance is not finite");
  for (int i = 0; i < 3; ++i)
    if (Prr(i, i) < 0) return std::string("negative robot variance");
  // The robot block must itself be positive semi-definite (a closed-form 3x3 eigen solve).
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(Eigen::Matrix3d(Prr), Eigen::EigenvaluesOnly);
  const Eigen::Vector3d lambda = eig.eigenvalues();
  if (!(lambda(0) >= -1e-9 * std::max(lambda(2), 0.0)))
    return std::string("robot covariance is not positive semi-definite");
  if (!full) return std::nullopt;
  const auto P = state.cov();
  if (!state.mean().allFinite()) return std::string("state estimate is not finite");
  if (!P.allFinite()) return std::string("covariance is not finite");
  const double scale = P.diagonal().cwiseAbs().maxCoeff();
  for (int i = 0; i < P.rows(); ++i)
    if (P(i, i) < 0) return "negative variance at state index " + std::to_string(i);
  if ((P - P.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale)
    return std::string("covariance is not symmetric");
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(P);
  if (ldlt.info() != Eigen::Success) return std::string("covariance factorisation failed");
  const double min_pivot = ldlt.vectorD().minCoeff();
  if (min_pivot < -1e-9 * scale) {
    std::ostringstream s;
    s << "covariance is not positive semi-definite (LDLT pivot " << min_pivot << ")";
    return s.str();
  }
  return std::nullopt;
}

}  // namespace ocslam::estimators
