#pragma once
// The measurement-model interface. Every landmark measurement ocslam knows is a function of the
// landmark position in the robot frame, r = C(phi)^T (p_L - p_R):
//   range-bearing h = [|r|, atan2(r_y, r_x)], bearing-only h = atan2(r_y, r_x), Cartesian h = r.
// With A = grad h(r) C(phi)^T the Jacobian is H = A [-I2, -J (p_L - p_R), I2] on (p_R, phi, p_L)
// (docs/oc-ekf.md), so a model states h(r), grad h(r) and, if it has one, the inverse r(z).

#include <Eigen/Core>
#include <memory>
#include <string>

#include "ocslam/core/pose2.h"
#include "ocslam/core/types.h"

namespace ocslam::core {

class MeasurementModel {
 public:
  virtual ~MeasurementModel() = default;

  virtual std::string name() const = 0;
  /// Measurement dimension m (1 or 2).
  virtual int dim() const = 0;
  /// True if component i is an angle (wrapped innovations, unwrapped sigma points).
  virtual bool isAngle(int i) const = 0;
  /// h(r).
  virtual MeasVec fromRelative(const Eigen::Vector2d& r) const = 0;
  /// grad h(r): m x 2.
  virtual MeasJacRel jacobianRelative(const Eigen::Vector2d& r) const = 0;
  /// True if one measurement determines the landmark (range-bearing, Cartesian).
  virtual bool invertible() const = 0;
  /// r = h^-1(z); only for invertible models.
  virtual Eigen::Vector2d toRelative(const MeasVec& z) const = 0;

  /// h(x_R, p_L) (the paper's (17) without noise).
  MeasVec predict(const core::Pose2& x_R, const Eigen::Vector2d& p_L) const;
  /// g(x_R, z) = p_R + C(phi) r(z): the inverse (initialisation) model (42).
  Eigen::Vector2d inverse(const core::Pose2& x_R, const MeasVec& z) const;
  /// z1 - z2 with angular components wrapped.
  MeasVec difference(const MeasVec& z1, const MeasVec& z2) const;

  /// Analytic Jacobians. The position terms use the difference vector dp = p_L - p_R, the
  /// rotation and grad h use the heading phi and r = C(phi)^T dp_grad. Passing different points
  /// is what FEJ/OC/Ideal linearisation policies do (docs/oc-ekf.md, C2).
  void jacobians(double phi, const Eigen::Vector2d& dp, MeasJacRobot* H_R,
                 MeasJacLandmark* H_L) const;
};

using MeasurementModelPtr = std::shared_ptr<const MeasurementModel>;

}  // namespace ocslam::core
