#pragma once
// Ekf: the EKF family of the paper's comparisons, one filter with a linearisation-point policy
// (as OpenVINS keeps FEJ in the state and picks the point through one option):
//   kStandard                 Std-EKF: every Jacobian at the current (sequentially updated)
//                             estimate; Phi_R(p_{k|k}, p_{k+1|k}).
//   kIdeal                    Ideal-EKF: Jacobians at the true states (needs TRUTH lines);
//                             the means still use the estimates.
//   kFirstEstimates           FEJ-EKF: Phi_R(p_{k|k-1}, p_{k+1|k}), H at the landmark's first
//                             estimate and the step's prior robot pose.
//   kObservabilityConstrained OC-EKF: the points closest to the latest estimates that satisfy
//                             the observability conditions C1/C2.
// The rules are those of docs/oc-ekf.md (from Huang et al., IJRR 2010). FEJ and OC share one
// bookkeeping: the robot's and each landmark's entry of the filter's nullspace, n_R and n_L.
// C1 holds because n_R advances by exactly (p_end - p_start) of every Phi_R, and C2 because every
// H evaluates its position terms at a difference p_L^H - p_R^H = n_L - n_R.

#include <vector>

#include "ocslam/estimators/estimator.h"

namespace ocslam::estimators {

enum class LinearizationPoint { kStandard, kIdeal, kFirstEstimates, kObservabilityConstrained };

class Ekf final : public LandmarkFilter {
 public:
  Ekf(LinearizationPoint policy, EstimatorOptions options = {});
  std::string name() const override;
  bool needsTruth() const override { return policy_ == LinearizationPoint::kIdeal; }
  void reset(const core::Recording& recording) override;
  /// The OC-EKF's propagation reads the next pose's landmark ids (its point p*_R); the
  /// other policies do not.
  bool readsUpcomingLandmarkIds() const override {
    return policy_ == LinearizationPoint::kObservabilityConstrained;
  }
  void setUpcomingLandmarkIds(const std::vector<int>& ids) override;

  LinearizationPoint policy() const { return policy_; }
  /// The robot's entry of the nullspace (FEJ/OC): n_R = p_{R,k|k-1} + D_{k-1}.
  const Eigen::Vector2d& robotNullspacePoint() const { return n_R_; }
  /// Landmark `slot`'s nullspace entry n_L (first estimate, shifted by D for the OC-EKF).
  const Eigen::Vector2d& landmarkNullspacePoint(int slot) const { return n_L_[slot]; }

 protected:
  PropagationLinearization linearizePropagation(const ControlVec& o, const ControlCov& Q,
                                                double dt) override;
  UpdateLinearization linearizeUpdate(int slot, const core::Observation& obs) override;
  InitializationLinearization linearizeInitialization(const core::Observation& obs) override;
  void afterPropagation(const PropagationLinearization& lin) override;
  void afterInitialization(int slot, const InitializationLinearization& lin) override;

 private:
  bool constrained() const {
    return policy_ == LinearizationPoint::kFirstEstimates ||
           policy_ == LinearizationPoint::kObservabilityConstrained;
  }
  const core::Pose2& truePose(int k) const;
  const Eigen::Vector2d& trueLandmark(int id) const;
  /// OC-EKF step 2: p*_R of the constrained least-squares problem over the landmarks O.
  Eigen::Vector2d constrainedRobotPoint(const std::vector<int>& next_ids);
  /// (phi, p_L - p_R) at which a measurement of `slot` (or a new landmark at p_L) is linearised.
  void measurementPoint(int slot, int id, const Eigen::Vector2d& p_L, double* phi,
                        Eigen::Vector2d* dp) const;

  LinearizationPoint policy_;
  core::Pose2 prior_ = core::Pose2::Zero();  ///< x_{R,k|k-1}: the pose before this step's updates
  Eigen::Vector2d n_R_ = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> n_L_;
  Eigen::Vector2d p_start_ = Eigen::Vector2d::Zero(), p_end_ = Eigen::Vector2d::Zero();
  std::vector<int> seen_slots_;
  std::vector<unsigned> seen_stamp_;  ///< per slot: stamp_ if already in this step's O
  unsigned stamp_ = 0;
  std::vector<int> upcoming_ids_;  ///< the OC-EKF's O for the next propagation (then cleared)
};

}  // namespace ocslam::estimators
