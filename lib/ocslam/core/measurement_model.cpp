#include "ocslam/core/measurement_model.h"

namespace ocslam::core {

MeasVec MeasurementModel::predict(const core::Pose2& x_R, const Eigen::Vector2d& p_L) const {
  const Eigen::Vector2d r = core::rotation(x_R(2)).transpose() * (p_L - x_R.head<2>());
  return fromRelative(r);
}

Eigen::Vector2d MeasurementModel::inverse(const core::Pose2& x_R, const MeasVec& z) const {
  return x_R.head<2>() + core::rotation(x_R(2)) * toRelative(z);  // (42)
}

MeasVec MeasurementModel::difference(const MeasVec& z1, const MeasVec& z2) const {
  MeasVec d = z1 - z2;
  for (int i = 0; i < d.size(); ++i)
    if (isAngle(i)) d(i) = core::wrapAngle(d(i));
  return d;
}

void MeasurementModel::jacobians(double phi, const Eigen::Vector2d& dp, MeasJacRobot* H_R,
                                 MeasJacLandmark* H_L) const {
  const Eigen::Matrix2d Ct = core::rotation(phi).transpose();
  const Eigen::Vector2d r = Ct * dp;
  const MeasJacLandmark A = jacobianRelative(r) * Ct;  // grad h(r) C(phi)^T
  H_R->resize(A.rows(), 3);
  H_R->leftCols<2>() = -A;
  H_R->col(2) = -A * core::perp(dp);  // -A J (p_L - p_R)
  *H_L = A;
}

}  // namespace ocslam::core
