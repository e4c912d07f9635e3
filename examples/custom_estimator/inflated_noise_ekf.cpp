#include "inflated_noise_ekf.h"

namespace example {

using namespace ocslam;

InflatedNoiseEkf::InflatedNoiseEkf(double factor, estimators::EstimatorOptions options)
    : LandmarkFilter(options), factor_(factor) {}

estimators::PropagationLinearization InflatedNoiseEkf::linearizePropagation(const ControlVec& o,
                                                                            const ControlCov& Q,
                                                                            double dt) {
  const core::Pose2 x = state_.robot();
  estimators::PropagationLinearization lin;
  lin.x_R = motion_->propagate(x, o, dt);
  // Phi_R and G_R at the current estimate (a standard EKF), with the inflated Q.
  lin.Phi_R = core::MotionModel::robotJacobian(x.head<2>(), lin.x_R.head<2>());
  const Eigen::MatrixXd G = motion_->noiseJacobian(x(2), o, dt);
  const Eigen::MatrixXd Qi = factor_ * factor_ * Eigen::MatrixXd(Q);
  lin.P_RR = lin.Phi_R * state_.robotCov() * lin.Phi_R.transpose() + G * Qi * G.transpose();
  return lin;
}

estimators::UpdateLinearization InflatedNoiseEkf::linearizeUpdate(int slot,
                                                                  const core::Observation& obs) {
  const core::Pose2 x = state_.robot();
  const Eigen::Vector2d p_L = state_.landmark(slot);
  estimators::UpdateLinearization lin;
  lin.z_hat = measurement_->predict(x, p_L);
  measurement_->jacobians(x(2), p_L - x.head<2>(), &lin.H_R, &lin.H_L);
  lin.S = innovationCovariance(slot, lin.H_R, lin.H_L, obs.R);  // H P H^T + R
  return lin;
}

estimators::InitializationLinearization InflatedNoiseEkf::linearizeInitialization(
    const core::Observation& obs) {
  const core::MeasurementModel& model = initializationModel();
  const core::Pose2 x = state_.robot();
  estimators::InitializationLinearization lin;
  lin.p_L = model.inverse(x, obs.z);
  model.jacobians(x(2), lin.p_L - x.head<2>(), &lin.H_R, &lin.H_L);
  initializationFromJacobians(obs.R, &lin);  // A_x and P_LL of the inverted measurement
  return lin;
}

}  // namespace example
