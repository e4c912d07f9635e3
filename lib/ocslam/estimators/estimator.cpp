#include "ocslam/estimators/estimator.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <stdexcept>

#include "ocslam/eval/chi_square.h"

namespace ocslam::estimators {

void Estimator::reset(const core::Recording& recording) {
  if (!recording.motion || !recording.measurement)
    throw std::invalid_argument("recording has no motion or measurement model");
  motion_ = recording.motion;
  measurement_ = recording.measurement;
  truth_poses_ = recording.hasTruth() ? &recording.truth : nullptr;
  truth_landmarks_ = &recording.truth_landmarks;
  if (needsTruth() && !truth_poses_)
    throw std::invalid_argument(name() + " needs a recording with TRUTH lines");
  int reserve = options_.reserve_landmarks;
  if (reserve <= 0) reserve = static_cast<int>(recording.landmarkCount());
  state_ = SlamState(recording.start, recording.start_cov, reserve);
  step_ = 0;
  counters_ = EstimatorCounters{};
  jacobian_log_.clear();
  const int cap = 3 + 2 * std::max(reserve, 8);
  PHt_buffer_.resize(cap, kMaxMeasurementDim);
  K_buffer_.resize(cap, kMaxMeasurementDim);
  W_buffer_.resize(cap, kMaxMeasurementDim);
}

bool Estimator::passesGate(const MeasCov& S, const MeasVec& nu) {
  if (!options_.gate) return true;
  const double d2 = nu.dot(S.ldlt().solve(nu));
  const double threshold =
      eval::chiSquareQuantile(options_.gate_probability, static_cast<double>(nu.size()));
  if (d2 > threshold) {
    ++counters_.outliers_rejected;
    return false;
  }
  return true;
}

bool Estimator::kalmanUpdate(const Eigen::Ref<const Eigen::MatrixXd>& PHt, const MeasCov& S,
                             const MeasVec& nu) {
  const int n = state_.dim(), m = static_cast<int>(nu.size());
  Eigen::LLT<MeasCov> llt(S);
  if (llt.info() != Eigen::Success) return false;
  if (K_buffer_.rows() < n) {
    K_buffer_.resize(2 * n, kMaxMeasurementDim);
    W_buffer_.resize(2 * n, kMaxMeasurementDim);
  }
  // K = P H^T S^-1 (22); x += K nu (23).
  auto K = K_buffer_.topLeftCorner(n, m);
  K = llt.solve(PHt.transpose()).transpose();
  state_.mean().noalias() += K * nu;
  state_.setRobot(state_.robot());  // wraps the heading
  // P -= K S K^T = (P H^T L^-T)(P H^T L^-T)^T with S = L L^T (24): a symmetric rank-m update
  // of the lower triangle, then mirrored, so P stays exactly symmetric.
  auto W = W_buffer_.topLeftCorner(n, m);
  W = llt.matrixL().solve(PHt.transpose()).transpose();
  state_.cov().selfadjointView<Eigen::Lower>().rankUpdate(W, -1.0);
  state_.mirrorLowerToUpper();
  return true;
}

void LandmarkFilter::reset(const core::Recording& recording) {
  Estimator::reset(recording);
  cross_buffer_.resize(3, PHt_buffer_.rows());
}

void LandmarkFilter::propagate(const ControlVec& o, const ControlCov& Q, double dt,
                               const std::vector<int>& next_ids) {
  const PropagationLinearization lin = linearizePropagation(o, Q, dt, next_ids);
  const int n = state_.dim();
  auto P = state_.cov();
  if (n > 3) {
    // (32) P_RL <- Phi_R P_RL, one 3 x (n-3) block product, mirrored into P_LR.
    if (cross_buffer_.cols() < n) cross_buffer_.resize(3, 2 * n);
    auto tmp = cross_buffer_.leftCols(n - 3);
    tmp.noalias() = lin.Phi_R * P.block(0, 3, 3, n - 3);
    P.block(0, 3, 3, n - 3) = tmp;
    P.block(3, 0, n - 3, 3) = tmp.transpose();
  }
  P.topLeftCorner<3, 3>() = 0.5 * (lin.P_RR + lin.P_RR.transpose());  // (33)
  state_.setRobot(lin.x_R);
  ++step_;
  ++counters_.propagations;
  if (options_.log_jacobians) {
    JacobianRecord rec;
    rec.propagation = true;
    rec.step = step_ - 1;
    rec.Phi_R = lin.Phi_R;
    jacobian_log_.push_back(rec);
  }
  afterPropagation(lin);
}

ObservationOutcome LandmarkFilter::observe(const core::Observation& obs) {
  const int slot = state_.slotOf(obs.landmark_id);
  if (obs.landmark_id < 0) return ObservationOutcome::kSkipped;
  if (slot < 0) {
    // First sight: initialise (42)-(51); the measurement is not also used as an update.
    const InitializationLinearization lin = linearizeInitialization(obs);
    Eigen::Matrix<double, 2, Eigen::Dynamic> P_Lx = lin.A_x * state_.cov().topRows(3);  // (49)-(50)
    const int new_slot = state_.addLandmark(obs.landmark_id, lin.p_L, P_Lx, lin.P_LL);
    ++counters_.initializations;
    if (options_.log_jacobians) {
      JacobianRecord rec;
      rec.step = step_;
      rec.slot = new_slot;
      rec.initialization = true;
      rec.H_R = lin.H_R;
      rec.H_L = lin.H_L;
      jacobian_log_.push_back(rec);
    }
    afterInitialization(new_slot, lin);
    return ObservationOutcome::kInitialized;
  }
  const UpdateLinearization lin = linearizeUpdate(slot, obs);
  const MeasVec nu = measurement_->difference(obs.z, lin.z_hat);
  if (!passesGate(lin.S, nu)) return ObservationOutcome::kRejected;
  const int n = state_.dim(), m = static_cast<int>(nu.size());
  const int li = SlamState::index(slot);
  auto P = state_.cov();
  // P H^T touches only the 5 non-zero columns of H (40).
  if (PHt_buffer_.rows() < n) PHt_buffer_.resize(2 * n, kMaxMeasurementDim);
  auto PHt = PHt_buffer_.topLeftCorner(n, m);
  PHt.noalias() = P.leftCols(3) * lin.H_R.transpose();
  PHt.noalias() += P.middleCols(li, 2) * lin.H_L.transpose();
  if (!kalmanUpdate(PHt, lin.S, nu)) return ObservationOutcome::kRejected;
  ++counters_.updates;
  if (options_.log_jacobians) {
    JacobianRecord rec;
    rec.step = step_;
    rec.slot = slot;
    rec.H_R = lin.H_R;
    rec.H_L = lin.H_L;
    jacobian_log_.push_back(rec);
  }
  return ObservationOutcome::kUpdated;
}

}  // namespace ocslam::estimators
