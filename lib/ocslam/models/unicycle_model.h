#pragma once
// The corner-log unicycle model: o = (v, w), d = [v dt, 0], dphi = w dt
// (docs/formats.md, "Corner log (corner-log 1)", motion model).

#include "ocslam/core/motion_model.h"

namespace ocslam::models {

class UnicycleModel final : public core::MotionModel {
 public:
  std::string name() const override { return "unicycle"; }
  int controlDim() const override { return 2; }
  core::BodyIncrement increment(const ControlVec& o, double dt) const override;
  ControlJac incrementJacobian(const ControlVec& o, double dt) const override;
};

}  // namespace ocslam::models
