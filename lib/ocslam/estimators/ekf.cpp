#include "ocslam/estimators/ekf.h"

#include <Eigen/LU>
#include <algorithm>
#include <stdexcept>

#include "ocslam/estimators/covariance_propagation.h"

namespace ocslam::estimators {

Ekf::Ekf(LinearizationPoint policy, EstimatorOptions options)
    : LandmarkFilter(options), policy_(policy) {}

std::string Ekf::name() const {
  switch (policy_) {
    case LinearizationPoint::kStandard:
      return "std-ekf";
    case LinearizationPoint::kIdeal:
      return "ideal-ekf";
    case LinearizationPoint::kFirstEstimates:
      return "fej-ekf";
    case LinearizationPoint::kObservabilityConstrained:
      return "oc-ekf";
  }
  return "ekf";
}

void Ekf::reset(const core::Recording& recording) {
  LandmarkFilter::reset(recording);
  prior_ = state_.robot();  // p_{R,0|-1} = the initial pose
  n_R_ = prior_.head<2>();  // D_{-1} = 0
  n_L_.clear();
  n_L_.reserve(state_.ids().capacity());
  seen_slots_.clear();
  seen_slots_.reserve(state_.ids().capacity());
  seen_stamp_.assign(state_.ids().capacity(), 0);
  stamp_ = 0;
  upcoming_ids_.clear();
}

void Ekf::setUpcomingLandmarkIds(const std::vector<int>& ids) {
  if (readsUpcomingLandmarkIds()) upcoming_ids_.assign(ids.begin(), ids.end());
}

const core::Pose2& Ekf::truePose(int k) const {
  const std::vector<core::Pose2>* truth = truthPoses();
  if (!truth || k < 0 || k >= static_cast<int>(truth->size()))
    throw std::invalid_argument("ideal-ekf: no true pose for step " + std::to_string(k));
  return (*truth)[k];
}

const Eigen::Vector2d& Ekf::trueLandmark(int id) const {
  const auto it = truthLandmarks()->find(id);
  if (it == truthLandmarks()->end())
    throw std::invalid_argument("ideal-ekf: no true position for landmark " + std::to_string(id));
  return it->second;
}

Eigen::Vector2d Ekf::constrainedRobotPoint(const std::vector<int>& next_ids) {
  // min |p*_R - p_R|^2 + sum_i |p*_Li - p_Li|^2  s.t.  p*_Li - p*_R = c_i = n_Li - n_R
  // closed form: e_i = (p_Li - p_R) - c_i, p*_R = p_R + sum e_i / (|O| + 1).
  const Eigen::Vector2d p_R = state_.robot().head<2>();
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  // Each landmark counts once: a per-slot stamp marks the ones already summed (O(|O|), where a
  // search of the list would be O(|O|^2)).
  if (seen_stamp_.size() < n_L_.size()) seen_stamp_.resize(n_L_.capacity(), 0);
  if (++stamp_ == 0) {  // wrapped: clear the stamps
    std::fill(seen_stamp_.begin(), seen_stamp_.end(), 0);
    stamp_ = 1;
  }
  seen_slots_.clear();
  for (int id : next_ids) {
    const int slot = state_.slotOf(id);
    if (slot < 0 || seen_stamp_[slot] == stamp_) continue;
    seen_stamp_[slot] = stamp_;
    seen_slots_.push_back(slot);
    sum += (state_.landmark(slot) - p_R) - (n_L_[slot] - n_R_);
  }
  return p_R + sum / static_cast<double>(seen_slots_.size() + 1);
}

PropagationLinearization Ekf::linearizePropagation(const ControlVec& o, const ControlCov& Q,
                                                   double dt) {
  const core::Pose2 x = state_.robot();
  PropagationLinearization lin;
  lin.x_R = motion_->propagate(x, o, dt);  // (10) the mean uses the estimate
  double phi_G = x(2);
  switch (policy_) {
    case LinearizationPoint::kStandard:
      p_start_ = x.head<2>();
      p_end_ = lin.x_R.head<2>();
      break;
    case LinearizationPoint::kIdeal:
      p_start_ = truePose(step_).head<2>();
      p_end_ = truePose(step_ + 1).head<2>();
      phi_G = truePose(step_)(2);
      break;
    case LinearizationPoint::kFirstEstimates:
      p_start_ = n_R_;  // = p_{R,k|k-1}
      p_end_ = lin.x_R.head<2>();
      break;
    case LinearizationPoint::kObservabilityConstrained:
      p_start_ = constrainedRobotPoint(upcoming_ids_);
      upcoming_ids_.clear();  // they were this propagation's only
      p_end_ = lin.x_R.head<2>();
      break;
  }
  lin.Phi_R = core::MotionModel::robotJacobian(p_start_, p_end_);
  const ControlJac G = motion_->noiseJacobian(phi_G, o, dt);
  const Eigen::Matrix3d P_RR = state_.robotCov();
  if (G.cols() == 3) {  // 3-D odometry: fixed-size products
    const Eigen::Matrix3d G3 = G, Q3 = Q;
    lin.P_RR = propagateRobotCovariance(lin.Phi_R, P_RR, G3, Q3);
  } else {
    lin.P_RR = propagateRobotCovariance(lin.Phi_R, P_RR, G, Q);
  }
  return lin;
}

void Ekf::afterPropagation(const PropagationLinearization& lin) {
  prior_ = lin.x_R;
  // C1: n_R,k+1 = n_R,k + (p_end - p_start); for FEJ this is p_{R,k+1|k}, for the OC-EKF
  // p_{R,k+1|k} + D_k with D_k = D_{k-1} + p_{R,k|k-1} - p*_R.
  n_R_ += p_end_ - p_start_;
}

void Ekf::measurementPoint(int slot, int id, const Eigen::Vector2d& p_L, double* phi,
                           Eigen::Vector2d* dp) const {
  switch (policy_) {
    case LinearizationPoint::kStandard: {
      const core::Pose2 x = state_.robot();
      *phi = x(2);
      *dp = p_L - x.head<2>();
      return;
    }
    case LinearizationPoint::kIdeal: {
      const core::Pose2& xt = truePose(step_);
      *phi = xt(2);
      *dp = trueLandmark(id) - xt.head<2>();
      return;
    }
    case LinearizationPoint::kFirstEstimates:
    case LinearizationPoint::kObservabilityConstrained:
      *phi = prior_(2);  // phi_{k+1|k}
      // C2: p_L^H - p_R^H = n_L - n_R (FEJ: first estimate minus the step's prior position).
      *dp =
          slot >= 0 ? Eigen::Vector2d(n_L_[slot] - n_R_) : Eigen::Vector2d(p_L - prior_.head<2>());
      return;
  }
}

UpdateLinearization Ekf::linearizeUpdate(int slot, const core::Observation& obs) {
  const core::Pose2 x = state_.robot();
  const Eigen::Vector2d p_L = state_.landmark(slot);
  UpdateLinearization lin;
  lin.z_hat = measurement_->predict(x, p_L);  // the residual always uses the current estimates
  double phi = 0;
  Eigen::Vector2d dp;
  measurementPoint(slot, obs.landmark_id, p_L, &phi, &dp);
  measurement_->jacobians(phi, dp, &lin.H_R, &lin.H_L);
  lin.S = innovationCovariance(slot, lin.H_R, lin.H_L, obs.R);
  return lin;
}

InitializationLinearization Ekf::linearizeInitialization(const core::Observation& obs) {
  const core::MeasurementModel& model = initializationModel();  // range-bearing if delayed
  const core::Pose2 x = state_.robot();
  InitializationLinearization lin;
  lin.p_L = model.inverse(x, obs.z);  // (42) at the current estimate
  double phi = 0;
  Eigen::Vector2d dp;
  measurementPoint(-1, obs.landmark_id, lin.p_L, &phi, &dp);
  model.jacobians(phi, dp, &lin.H_R, &lin.H_L);
  initializationFromJacobians(obs.R, &lin);  // P_Lx = -H_L^-1 H_R P_Rx, P_LL (docs/oc-ekf.md)
  return lin;
}

void Ekf::afterInitialization(int slot, const InitializationLinearization& lin) {
  if (static_cast<int>(n_L_.size()) <= slot) n_L_.resize(slot + 1, Eigen::Vector2d::Zero());
  // C2 at the initialising step: n_L - n_R = p_L - p_{R,k+1|k}, i.e. n_L = p_L + D_k.
  n_L_[slot] = lin.p_L - prior_.head<2>() + n_R_;
}

}  // namespace ocslam::estimators
