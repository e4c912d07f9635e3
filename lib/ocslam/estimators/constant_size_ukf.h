#pragma once
// ConstantSizeUkf: the paper's quadratic-complexity UKF (Section IV) and the OC-UKF (Section VI,
// Algorithm 1), one filter with a regression policy.
//   Propagation (29)-(36): sigma points over [x_R; o] only (n = 3 + n_o), inferred
//     [Phi_R G_R] = P_yx P_xx^-1 (31) carries the cross-covariance (32)-(33).
//   Update (38)-(40): sigma points over [x_R; p_Lj] (n = 5); the inferred H = A_1 (39) enters
//     the shared Kalman update with S = P_zz + R (21)-(24).
//   Initialisation (45)-(51): sigma points over [x_R; z]; p_L = y_bar (46), P_LL = P_yy,
//     P_Lx = A_x P_Rx (49)-(50); the inferred H of that measurement is (53).
// kObservabilityConstrained replaces the update regression by the constrained one (61)-(65):
//   A_1 = P_zx L^T (L P_xx L^T)^-1 L, L = [I 0] (I - U (U^T U)^-1 U^T), U = [Pi; N_Lj],
// where Pi = Phi_R,k-1 ... Phi_R,ko N_R is kept up to date after every propagation (60), (65),
// and N = null(H_ko) of the first landmark's initialisation (57).

#include <vector>

#include "ocslam/estimators/estimator.h"

namespace ocslam::estimators {

struct UnscentedWeights;

enum class RegressionPolicy { kStandard, kObservabilityConstrained };

class ConstantSizeUkf final : public LandmarkFilter {
 public:
  ConstantSizeUkf(RegressionPolicy policy, EstimatorOptions options = {});
  std::string name() const override;
  void reset(const core::Recording& recording) override;

  RegressionPolicy policy() const { return policy_; }
  /// True once the first landmark has defined N (57).
  bool nullspaceInitialized() const { return nullspace_ready_; }
  /// Pi = Phi_R,k-1 ... Phi_R,ko N_R (3 x 3).
  const Eigen::Matrix3d& propagatedRobotNullspace() const { return Pi_; }
  /// N_Lj (2 x 3).
  const Eigen::Matrix<double, 2, 3>& landmarkNullspace(int slot) const { return N_L_[slot]; }

 protected:
  PropagationLinearization linearizePropagation(const ControlVec& o, const ControlCov& Q,
                                                double dt) override;
  UpdateLinearization linearizeUpdate(int slot, const core::Observation& obs) override;
  InitializationLinearization linearizeInitialization(const core::Observation& obs) override;
  void afterPropagation(const PropagationLinearization& lin) override;
  void afterInitialization(int slot, const InitializationLinearization& lin) override;

 private:
  /// The transforms, instantiated for the sizes that occur (NO controls, M measurements).
  template <int NO>
  PropagationLinearization propagationTransform(const ControlVec& o, const ControlCov& Q,
                                                double dt);
  template <int NO>
  PropagationLinearization propagationFast(const ControlVec& o, double dt,
                                           const UnscentedWeights& w, const Eigen::Matrix3d& LR,
                                           const Eigen::Matrix<double, NO, NO>& LQ);
  template <int M>
  UpdateLinearization updateTransform(int slot, const core::Observation& obs);

  RegressionPolicy policy_;
  bool nullspace_ready_ = false;
  Eigen::Matrix3d Pi_ = Eigen::Matrix3d::Identity();
  std::vector<Eigen::Matrix<double, 2, 3>> N_L_;
};

/// The constrained regression (63)-(64): A_1 = P_zx L^T (L P_xx L^T)^-1 L with
/// L = [I_2 0] (I_5 - U (U^T U)^-1 U^T). Exposed for tests (A_1 U = 0).
Eigen::Matrix<double, Eigen::Dynamic, 5, 0, kMaxMeasurementDim, 5> constrainedRegression(
    const Eigen::Matrix<double, Eigen::Dynamic, 5, 0, kMaxMeasurementDim, 5>& Pzx,
    const Eigen::Matrix<double, 5, 5>& Pxx, const Eigen::Matrix<double, 5, 3>& U);

}  // namespace ocslam::estimators
