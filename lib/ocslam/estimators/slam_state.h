#pragma once
// SlamState: the one state container every estimator shares.
//   x = [p_R; phi_R; p_L1; ...; p_LM]  (paper eq. 26), landmarks in the order first seen,
//   P = the full covariance, with block access for the robot and each landmark.
// Storage is reserved ahead (and grown geometrically), so augmenting the state on first sight
// does not reallocate at every landmark and the per-step path never allocates. The covariance
// lives in a larger buffer whose leading dimension is a multiple of 8 doubles, at a row offset
// that puts every column on a 64-byte boundary, so the O(n^2) update streams aligned vectors.

#include <Eigen/Core>
#include <algorithm>
#include <climits>
#include <utility>
#include <vector>

#include "ocslam/core/pose2.h"

namespace ocslam::estimators {

class SlamState {
 public:
  SlamState() = default;
  SlamState(const core::Pose2& x0, const Eigen::Matrix3d& P0, int reserve_landmarks = 0);
  SlamState(const SlamState& other);
  SlamState& operator=(const SlamState& other);
  SlamState(SlamState&& other) noexcept;
  SlamState& operator=(SlamState&& other) noexcept;

  /// State dimension n = 3 + 2 M.
  int dim() const { return n_; }
  int landmarkCount() const { return static_cast<int>(ids_.size()); }

  /// Slot of landmark `id`, or -1 if it is not in the state.
  int slotOf(int id) const {
    const auto it = std::lower_bound(slot_.begin(), slot_.end(), std::pair<int, int>(id, INT_MIN));
    return it != slot_.end() && it->first == id ? it->second : -1;
  }
  int idAt(int slot) const { return ids_[slot]; }
  const std::vector<int>& ids() const { return ids_; }
  /// Index of landmark `slot` in the state vector.
  static int index(int slot) { return 3 + 2 * slot; }

  // Whole-state views (n x 1, n x n).
  auto mean() { return x_.head(n_); }
  auto mean() const { return x_.head(n_); }
  auto cov() { return P_.block(off_, 0, n_, n_); }
  auto cov() const { return P_.block(off_, 0, n_, n_); }

  // Robot and landmark blocks.
  core::Pose2 robot() const { return x_.head<3>(); }
  void setRobot(const core::Pose2& x);
  Eigen::Vector2d landmark(int slot) const { return x_.segment<2>(index(slot)); }
  auto robotCov() const { return P_.block<3, 3>(off_, 0); }
  auto landmarkCov(int slot) const { return P_.block<2, 2>(off_ + index(slot), index(slot)); }

  /// Adds landmark `id` with mean p, cross-covariance P_Lx (2 x n, against the current state)
  /// and covariance P_LL; returns its slot.
  int addLandmark(int id, const Eigen::Vector2d& p, const Eigen::Ref<const Eigen::MatrixXd>& P_Lx,
                  const Eigen::Matrix2d& P_LL);
  /// The same with P_Lx = A_x P_Rx (49)-(50), A_x the 2 x 3 derivative of p_L with respect to
  /// the robot pose: the cross block is formed in place, without a 2 x n temporary.
  int addLandmarkFromRobot(int id, const Eigen::Vector2d& p, const Eigen::Matrix<double, 2, 3>& A_x,
                           const Eigen::Matrix2d& P_LL);

  /// P <- P - W W^T for an n x m W, over both triangles in one pass: every entry is read and
  /// written once, and (i, j) and (j, i) are computed by the same expression, so P stays exactly
  /// symmetric. The Kalman update's covariance step (24).
  void subtractOuterProduct(const Eigen::Ref<const Eigen::MatrixXd>& W);

  /// Copies the strictly lower triangle onto the upper one.
  void mirrorLowerToUpper();
  /// P <- (P + P^T) / 2.
  void symmetrize();

 private:
  void reserve(int n);
  Eigen::VectorXd x_;
  Eigen::MatrixXd P_;  ///< the covariance is P_.block(off_, 0, cap_, cap_)
  int n_ = 0;
  int cap_ = 0;
  int off_ = 0;
  /// (id, slot) sorted by id: a binary search per lookup, and no allocation per landmark
  /// within the reserved capacity (a hash map allocates a node for each).
  std::vector<std::pair<int, int>> slot_;
  std::vector<int> ids_;
};

/// The kernel of SlamState::subtractOuterProduct: C <- C - W W^T for the n x n column-major C
/// (leading dimension ldc) and the n x m column-major W (leading dimension ldw). Each entry is
/// the same floating-point expression whatever the instruction set the kernel runs with, so the
/// result does not depend on the machine's vector width.
void symmetricDowndate(double* C, Eigen::Index ldc, int n, const double* W, Eigen::Index ldw,
                       int m);

}  // namespace ocslam::estimators
