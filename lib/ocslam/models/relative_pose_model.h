#pragma once
// Relative-pose odometry (the iSAM/GTSAM graph's ODOMETRY records): o = (dx, dy, dphi), the
// motion from the previous pose to the next expressed in the previous pose's frame. It fits the
// common shape p' = p + C(phi) d, phi' = phi + dphi (motion_model.h) with d = (dx, dy) and
// dphi = dphi, which is exactly SE(2) composition x_i (+) o. The time step is ignored: the control
// is the whole increment.

#include "ocslam/core/motion_model.h"

namespace ocslam::models {

class RelativePoseModel final : public core::MotionModel {
 public:
  std::string name() const override { return "relative-pose"; }
  int controlDim() const override { return 3; }
  /// d = (o0, o1), dphi = o2; dt is ignored.
  core::BodyIncrement increment(const ControlVec& o, double dt) const override;
  /// The identity: the increment is the control.
  ControlJac incrementJacobian(const ControlVec& o, double dt) const override;
};

}  // namespace ocslam::models
