#pragma once
// Planar robot pose x_R = [p_R; phi_R] (paper eq. 26) and the small SE(2) helpers the models need.

#include <Eigen/Core>
#include <cmath>

#include "ocslam/core/angles.h"

namespace ocslam::core {

/// [x, y, phi] of the robot in the global frame: the filters' state vector form. As a rigid
/// motion it is T_G_R, robot-frame coordinates into global ones (core::Se2d::fromPose, se2.h).
using Pose2 = Eigen::Vector3d;

/// C(phi): rotation from the robot frame to the global frame.
inline Eigen::Matrix2d rotation(double phi) {
  const double c = std::cos(phi), s = std::sin(phi);
  Eigen::Matrix2d C;
  C << c, -s, s, c;
  return C;
}

/// J = [[0, -1], [1, 0]]: J v is v rotated by +90 degrees (d C(phi)/d phi = J C(phi)).
inline Eigen::Vector2d perp(const Eigen::Vector2d& v) { return Eigen::Vector2d(-v.y(), v.x()); }

inline Eigen::Matrix2d skewJ() {
  Eigen::Matrix2d J;
  J << 0, -1, 1, 0;
  return J;
}

}  // namespace ocslam::core
