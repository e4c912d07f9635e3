#pragma once
// The motion-model interface. Every motion model ocslam knows (unicycle, relative-pose odometry,
// Ackermann) moves the position by a body-frame increment rotated by the heading:
//
//   p_{k+1} = p_k + C(phi_k) d(o_k),   phi_{k+1} = phi_k + dphi(o_k)          (the paper's (10))
//
// so a model only states its increment [d; dphi](o, dt) and that increment's Jacobian; the
// propagation f, its robot Jacobian Phi_R and noise Jacobian G_R follow from that shape
// (docs/oc-ekf.md: Phi_R(p_start, p_end) = [[I2, J (p_end - p_start)], [0, 1]]).

#include <Eigen/Core>
#include <memory>
#include <string>

#include "ocslam/core/pose2.h"
#include "ocslam/core/types.h"

namespace ocslam::core {

/// The body-frame pose increment of one propagation.
struct BodyIncrement {
  Eigen::Vector2d d = Eigen::Vector2d::Zero();  ///< position increment in the robot frame
  double dphi = 0.0;                            ///< heading increment
};

class MotionModel {
 public:
  virtual ~MotionModel() = default;

  /// Short name used in reports ("unicycle", "relative-pose", "ackermann").
  virtual std::string name() const = 0;

  /// Dimension n_o of the control (odometry) vector o.
  virtual int controlDim() const = 0;

  /// [d; dphi] as a function of the control o held for dt seconds.
  virtual BodyIncrement increment(const ControlVec& o, double dt) const = 0;

  /// 3 x n_o derivative of [d; dphi] with respect to o (at o, dt).
  virtual ControlJac incrementJacobian(const ControlVec& o, double dt) const = 0;

  /// f(x_R, o): the propagated pose, heading wrapped to (-pi, pi].
  core::Pose2 propagate(const core::Pose2& x, const ControlVec& o, double dt) const;

  /// Phi_R(p_start, p_end) = [[I2, J (p_end - p_start)], [0, 1]] (docs/oc-ekf.md).
  static Eigen::Matrix3d robotJacobian(const Eigen::Vector2d& p_start,
                                       const Eigen::Vector2d& p_end);

  /// G_R = [[C(phi) dd/do], [ddphi/do]]: 3 x n_o noise Jacobian at heading phi.
  ControlJac noiseJacobian(double phi, const ControlVec& o, double dt) const;
};

using MotionModelPtr = std::shared_ptr<const MotionModel>;

}  // namespace ocslam::core
