#include "ocslam/estimators/slam_state.h"

#include <algorithm>
#include <stdexcept>

namespace ocslam::estimators {

SlamState::SlamState(const core::Pose2& x0, const Eigen::Matrix3d& P0, int reserve_landmarks) {
  reserve(3 + 2 * std::max(reserve_landmarks, 8));
  n_ = 3;
  x_.head<3>() = x0;
  x_(2) = core::wrapAngle(x_(2));
  P_.topLeftCorner<3, 3>() = P0;
}

void SlamState::reserve(int n) {
  if (n <= x_.size()) return;
  const int cap = std::max<int>(n, static_cast<int>(x_.size()) * 2);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(cap);
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(cap, cap);
  x.head(n_) = x_.head(n_);
  P.topLeftCorner(n_, n_) = P_.topLeftCorner(n_, n_);
  x_.swap(x);
  P_.swap(P);
}

void SlamState::setRobot(const core::Pose2& x) {
  x_.head<3>() = x;
  x_(2) = core::wrapAngle(x(2));
}

int SlamState::addLandmark(int id, const Eigen::Vector2d& p,
                           const Eigen::Ref<const Eigen::MatrixXd>& P_Lx,
                           const Eigen::Matrix2d& P_LL) {
  if (slot_.count(id)) throw std::logic_error("landmark already in the state");
  if (P_Lx.rows() != 2 || P_Lx.cols() != n_) throw std::logic_error("P_Lx must be 2 x n");
  reserve(n_ + 2);
  const int slot = landmarkCount();
  x_.segment<2>(n_) = p;
  P_.block(n_, 0, 2, n_) = P_Lx;  // (51) [A_x 0] P
  P_.block(0, n_, n_, 2) = P_Lx.transpose();
  P_.block<2, 2>(n_, n_) = 0.5 * (P_LL + P_LL.transpose());
  n_ += 2;
  slot_.emplace(id, slot);
  ids_.push_back(id);
  return slot;
}

void SlamState::mirrorLowerToUpper() {
  for (int j = 1; j < n_; ++j) P_.block(0, j, j, 1) = P_.block(j, 0, 1, j).transpose();
}

void SlamState::symmetrize() {
  for (int j = 0; j < n_; ++j)
    for (int i = j + 1; i < n_; ++i) {
      const double v = 0.5 * (P_(i, j) + P_(j, i));
      P_(i, j) = v;
      P_(j, i) = v;
    }
}

}  // namespace ocslam::estimators
