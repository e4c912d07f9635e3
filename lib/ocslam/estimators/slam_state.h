#pragma once
// SlamState: the one state container every estimator shares.
//   x = [p_R; phi_R; p_L1; ...; p_LM]  (paper eq. 26), landmarks in the order first seen,
//   P = the full covariance, with block access for the robot and each landmark.
// Storage is reserved ahead (and grown geometrically), so augmenting the state on first sight
// does not reallocate at every landmark and the per-step path never allocates.

#include <Eigen/Core>
#include <unordered_map>
#include <vector>

#include "ocslam/core/pose2.h"

namespace ocslam::estimators {

class SlamState {
 public:
  SlamState() = default;
  SlamState(const core::Pose2& x0, const Eigen::Matrix3d& P0, int reserve_landmarks = 0);

  /// State dimension n = 3 + 2 M.
  int dim() const { return n_; }
  int landmarkCount() const { return static_cast<int>(ids_.size()); }

  /// Slot of landmark `id`, or -1 if it is not in the state.
  int slotOf(int id) const {
    const auto it = slot_.find(id);
    return it == slot_.end() ? -1 : it->second;
  }
  int idAt(int slot) const { return ids_[slot]; }
  const std::vector<int>& ids() const { return ids_; }
  /// Index of landmark `slot` in the state vector.
  static int index(int slot) { return 3 + 2 * slot; }

  // Whole-state views (n x 1, n x n).
  auto mean() { return x_.head(n_); }
  auto mean() const { return x_.head(n_); }
  auto cov() { return P_.topLeftCorner(n_, n_); }
  auto cov() const { return P_.topLeftCorner(n_, n_); }

  // Robot and landmark blocks.
  core::Pose2 robot() const { return x_.head<3>(); }
  void setRobot(const core::Pose2& x);
  Eigen::Vector2d landmark(int slot) const { return x_.segment<2>(index(slot)); }
  auto robotCov() const { return P_.topLeftCorner<3, 3>(); }
  auto landmarkCov(int slot) const { return P_.block<2, 2>(index(slot), index(slot)); }

  /// Adds landmark `id` with mean p, cross-covariance P_Lx (2 x n, against the current state)
  /// and covariance P_LL; returns its slot.
  int addLandmark(int id, const Eigen::Vector2d& p, const Eigen::Ref<const Eigen::MatrixXd>& P_Lx,
                  const Eigen::Matrix2d& P_LL);

  /// Copies the strictly lower triangle onto the upper one.
  void mirrorLowerToUpper();
  /// P <- (P + P^T) / 2.
  void symmetrize();

 private:
  void reserve(int n);
  Eigen::VectorXd x_;
  Eigen::MatrixXd P_;
  int n_ = 0;
  std::unordered_map<int, int> slot_;
  std::vector<int> ids_;
};

}  // namespace ocslam::estimators
