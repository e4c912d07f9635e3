#include "ocslam/models/unicycle_model.h"

namespace ocslam::models {

core::BodyIncrement UnicycleModel::increment(const ControlVec& o, double dt) const {
  core::BodyIncrement inc;
  inc.d = Eigen::Vector2d(o(0) * dt, 0.0);
  inc.dphi = o(1) * dt;
  return inc;
}

ControlJac UnicycleModel::incrementJacobian(const ControlVec& /*o*/, double dt) const {
  ControlJac D(3, 2);
  D << dt, 0, 0, 0, 0, dt;
  return D;
}

}  // namespace ocslam::models
