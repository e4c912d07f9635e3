#include "ocslam/core/motion_model.h"

namespace ocslam::core {

core::Pose2 MotionModel::propagate(const core::Pose2& x, const ControlVec& o, double dt) const {
  const BodyIncrement inc = increment(o, dt);
  const double c = std::cos(x(2)), s = std::sin(x(2));
  core::Pose2 out;
  out(0) = x(0) + c * inc.d.x() - s * inc.d.y();  // (10) p + C(phi) d
  out(1) = x(1) + s * inc.d.x() + c * inc.d.y();
  out(2) = core::wrapAngle(x(2) + inc.dphi);
  return out;
}

Eigen::Matrix3d MotionModel::robotJacobian(const Eigen::Vector2d& p_start,
                                           const Eigen::Vector2d& p_end) {
  Eigen::Matrix3d Phi = Eigen::Matrix3d::Identity();
  Phi.block<2, 1>(0, 2) = core::perp(p_end - p_start);
  return Phi;
}

ControlJac MotionModel::noiseJacobian(double phi, const ControlVec& o, double dt) const {
  ControlJac D = incrementJacobian(o, dt);
  ControlJac G(3, D.cols());
  G.topRows<2>() = core::rotation(phi) * D.topRows<2>();
  G.row(2) = D.row(2);
  return G;
}

}  // namespace ocslam::core
