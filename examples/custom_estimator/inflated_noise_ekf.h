#pragma once
// InflatedNoiseEkf: a standard EKF that trusts its odometry less, the classic cure for an
// over-confident filter: every control covariance Q is multiplied by factor^2 (the control
// sigmas by `factor`). It is built on ocslam's shared constant-size filter loop
// (estimators::LandmarkFilter) and states only its linearisations, as the built-in EKFs do.

#include <ocslam/estimators/estimator.h>

namespace example {

class InflatedNoiseEkf final : public ocslam::estimators::LandmarkFilter {
 public:
  explicit InflatedNoiseEkf(double factor, ocslam::estimators::EstimatorOptions options = {});
  std::string name() const override { return "inflated-ekf"; }

 protected:
  ocslam::estimators::PropagationLinearization linearizePropagation(const ocslam::ControlVec& o,
                                                                    const ocslam::ControlCov& Q,
                                                                    double dt) override;
  ocslam::estimators::UpdateLinearization linearizeUpdate(
      int slot, const ocslam::core::Observation& obs) override;
  ocslam::estimators::InitializationLinearization linearizeInitialization(
      const ocslam::core::Observation& obs) override;

 private:
  double factor_;
};

}  // namespace example
