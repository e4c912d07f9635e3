#include "inflated_noise_ekf.h"

#include <Eigen/LU>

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
  const int li = estimators::SlamState::index(slot);
  const auto P = state_.cov();
  lin.S = lin.H_R * P.topLeftCorner<3, 3>() * lin.H_R.transpose() +
          lin.H_R * P.block<3, 2>(0, li) * lin.H_L.transpose() +
          lin.H_L * P.block<2, 3>(li, 0) * lin.H_R.transpose() +
          lin.H_L * P.block<2, 2>(li, li) * lin.H_L.transpose() + obs.R;
  return lin;
}

estimators::InitializationLinearization InflatedNoiseEkf::linearizeInitialization(
    const core::Observation& obs) {
  const core::MeasurementModel& model = initializationModel();
  const core::Pose2 x = state_.robot();
  estimators::InitializationLinearization lin;
  lin.p_L = model.inverse(x, obs.z);
  model.jacobians(x(2), lin.p_L - x.head<2>(), &lin.H_R, &lin.H_L);
  const Eigen::Matrix2d H_L_inv = Eigen::Matrix2d(lin.H_L).inverse();
  lin.A_x = -H_L_inv * lin.H_R;
  lin.P_LL = H_L_inv *
             (lin.H_R * state_.robotCov() * lin.H_R.transpose() + Eigen::Matrix2d(obs.R)) *
             H_L_inv.transpose();
  return lin;
}

}  // namespace example
