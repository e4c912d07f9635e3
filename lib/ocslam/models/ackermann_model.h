#pragma once
// The Guivant-Nebot car model of the Victoria Park truck (J. Guivant, E. Nebot, IEEE T-RA 17(3),
// 2001; shared/datasets/victoria_park_raw/SOURCE.md). The state is the pose of the LASER, which
// sits at body offset (a, b) from the rear-axle centre; the control is o = (ve, alpha), the speed
// measured by the encoder on the rear-left wheel and the front steering angle (positive left):
//
//   vc   = ve / (1 - tan(alpha) H / L)          encoder speed -> rear-axle-centre speed
//   w    = (vc / L) tan(alpha)                  turn rate
//   d    = dt [vc - w b, w a]                   laser displacement in the body frame
//   dphi = dt w
//
// i.e. the velocity of the body point (a, b) of a rigid body turning at rate w about the rear
// axle, held for dt. Valid while tan(alpha) H / L < 1 (|alpha| < 75 deg with the defaults; the
// truck's steering stays within +-0.6 rad).

#include "ocslam/core/motion_model.h"

namespace ocslam::models {

class AckermannModel final : public core::MotionModel {
 public:
  /// Car geometry in metres (info.txt and car.bmp of the dataset), each value named by its field.
  // NOLINTBEGIN(readability-magic-numbers)
  struct Parameters {
    double L = 2.83;  ///< wheelbase, rear axle to front axle
    double H = 0.76;  ///< lateral offset of the rear-left encoder wheel from the centreline
    /// Longitudinal offset of the laser from the REAR axle. info.txt gives a = 0.95 m, measured
    /// from the FRONT axle; the model needs L + 0.95 = 3.78 m, which is what the published
    /// implementations use (SOURCE.md, "Car parameters").
    double a = 3.78;
    double b = 0.5;  ///< lateral offset of the laser from the centreline (to the left)
  };
  // NOLINTEND(readability-magic-numbers)

  AckermannModel() = default;
  explicit AckermannModel(const Parameters& p) : p_(p) {}

  std::string name() const override { return "ackermann"; }
  int controlDim() const override { return 2; }
  core::BodyIncrement increment(const ControlVec& o, double dt) const override;
  /// Analytic 3 x 2 derivative of [d; dphi] with respect to (ve, alpha).
  ControlJac incrementJacobian(const ControlVec& o, double dt) const override;

  const Parameters& parameters() const { return p_; }
  /// Rear-axle-centre speed vc for encoder speed ve and steering alpha.
  double centreSpeed(double ve, double alpha) const;

 private:
  Parameters p_;
};

}  // namespace ocslam::models
