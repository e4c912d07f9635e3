#include "ocslam/models/range_bearing_model.h"

#include <stdexcept>

namespace ocslam::models {

MeasVec RangeBearingModel::fromRelative(const Eigen::Vector2d& r) const {
  MeasVec z(2);
  z << r.norm(), std::atan2(r.y(), r.x());
  return z;
}

MeasJacRel RangeBearingModel::jacobianRelative(const Eigen::Vector2d& r) const {
  const double q = r.squaredNorm(), rho = std::sqrt(q);
  MeasJacRel G(2, 2);
  G << r.x() / rho, r.y() / rho, -r.y() / q, r.x() / q;
  return G;
}

Eigen::Vector2d RangeBearingModel::toRelative(const MeasVec& z) const {
  return Eigen::Vector2d(z(0) * std::cos(z(1)), z(0) * std::sin(z(1)));
}

MeasVec BearingOnlyModel::fromRelative(const Eigen::Vector2d& r) const {
  MeasVec z(1);
  z << std::atan2(r.y(), r.x());
  return z;
}

MeasJacRel BearingOnlyModel::jacobianRelative(const Eigen::Vector2d& r) const {
  const double q = r.squaredNorm();
  MeasJacRel G(1, 2);
  G << -r.y() / q, r.x() / q;
  return G;
}

Eigen::Vector2d BearingOnlyModel::toRelative(const MeasVec&) const {
  throw std::logic_error("bearing-only measurements cannot initialise a landmark alone");
}

}  // namespace ocslam::models
