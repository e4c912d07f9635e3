#include "ocslam/models/relative_pose_model.h"

namespace ocslam::models {

core::BodyIncrement RelativePoseModel::increment(const ControlVec& o, double /*dt*/) const {
  core::BodyIncrement inc;
  inc.d = Eigen::Vector2d(o(0), o(1));
  inc.dphi = o(2);
  return inc;
}

ControlJac RelativePoseModel::incrementJacobian(const ControlVec& /*o*/, double /*dt*/) const {
  return Eigen::Matrix3d::Identity();
}

}  // namespace ocslam::models
