#include "ocslam/estimators/full_state_ukf.h"

#include <stdexcept>

#include "ocslam/estimators/unscented_transform.h"

namespace ocslam::estimators {

void FullStateUkf::propagate(const ControlVec& o, const ControlCov& Q, double dt,
                             const std::vector<int>&) {
  const int n = state_.dim(), no = static_cast<int>(o.size()), N = n + no;
  Eigen::VectorXd mean(N);
  mean << state_.mean(), o;
  Eigen::MatrixXd Pxx = Eigen::MatrixXd::Zero(N, N);
  Pxx.topLeftCorner(n, n) = state_.cov();
  Pxx.bottomRightCorner(no, no) = Q;
  const UnscentedWeights w = unscentedWeights(N);
  if (drawSigmaPoints(mean, Pxx, w, &X_) > 0) ++counters_.cholesky_jitters;
  Y_.resize(n, X_.cols());
  for (int i = 0; i < X_.cols(); ++i) {
    Y_.col(i).head<3>() = motion_->propagate(X_.col(i).head<3>(), X_.col(i).tail(no), dt);
    Y_.col(i).tail(n - 3) = X_.col(i).segment(3, n - 3);  // landmarks do not move
  }
  unwrapAngleRows(1u << 2, &Y_);
  Eigen::VectorXd y_bar;
  Eigen::MatrixXd Pyy;
  regressionMoments(X_, Y_, w, &y_bar, &Pyy);  // P_yx is not needed: the new state is y itself
  state_.mean() = y_bar;
  state_.setRobot(state_.robot());
  state_.cov() = Pyy;
  state_.symmetrize();
  ++step_;
  ++counters_.propagations;
}

ObservationOutcome FullStateUkf::observe(const core::Observation& obs) {
  if (obs.landmark_id < 0) return ObservationOutcome::kSkipped;
  const int slot = state_.slotOf(obs.landmark_id);
  const int n = state_.dim(), m = measurement_->dim();
  unsigned angle_rows = 0;
  for (int r = 0; r < m; ++r)
    if (measurement_->isAngle(r)) angle_rows |= 1u << r;

  if (slot < 0) {
    if (!measurement_->invertible())
      throw std::logic_error("full-ukf: the measurement model cannot initialise a landmark");
    // Initialisation over [x; z]: the regression points are [x; g(x_R, z)].
    const int N = n + m;
    Eigen::VectorXd mean(N);
    mean << state_.mean(), obs.z;
    Eigen::MatrixXd Pxx = Eigen::MatrixXd::Zero(N, N);
    Pxx.topLeftCorner(n, n) = state_.cov();
    Pxx.bottomRightCorner(m, m) = obs.R;
    const UnscentedWeights w = unscentedWeights(N);
    if (drawSigmaPoints(mean, Pxx, w, &X_) > 0) ++counters_.cholesky_jitters;
    Y_.resize(n + 2, X_.cols());
    for (int i = 0; i < X_.cols(); ++i) {
      Y_.col(i).head(n) = X_.col(i).head(n);
      Y_.col(i).tail<2>() = measurement_->inverse(X_.col(i).head<3>(), X_.col(i).tail(m));
    }
    unwrapAngleRows(1u << 2, &Y_);
    Eigen::VectorXd y_bar;
    Eigen::MatrixXd Pyy;
    regressionMoments(X_, Y_, w, &y_bar, &Pyy);
    const int new_slot =
        state_.addLandmark(obs.landmark_id, y_bar.tail<2>(), Pyy.bottomLeftCorner(2, n),
                           Pyy.bottomRightCorner<2, 2>());
    (void)new_slot;
    state_.mean() = y_bar;
    state_.setRobot(state_.robot());
    state_.cov() = Pyy;
    state_.symmetrize();
    ++counters_.initializations;
    return ObservationOutcome::kInitialized;
  }

  const int li = SlamState::index(slot);
  const UnscentedWeights w = unscentedWeights(n);
  const Eigen::VectorXd mean = state_.mean();
  const Eigen::MatrixXd Pxx = state_.cov();
  if (drawSigmaPoints(mean, Pxx, w, &X_) > 0) ++counters_.cholesky_jitters;
  Y_.resize(m, X_.cols());
  for (int i = 0; i < X_.cols(); ++i)
    Y_.col(i) = measurement_->predict(X_.col(i).head<3>(), X_.col(i).segment<2>(li));
  unwrapAngleRows(angle_rows, &Y_);
  Eigen::VectorXd z_bar;
  Eigen::MatrixXd Pzz, Pzx;
  regressionMoments(X_, Y_, w, &z_bar, &Pzz, &Pzx);
  MeasVec z_hat = z_bar;
  for (int r = 0; r < m; ++r)
    if (angle_rows & (1u << r)) z_hat(r) = core::wrapAngle(z_hat(r));
  const MeasCov S = MeasCov(Pzz) + obs.R;  // (21)
  const MeasVec nu = measurement_->difference(obs.z, z_hat);
  if (!passesGate(S, nu)) return ObservationOutcome::kRejected;
  const Eigen::MatrixXd Pxz = Pzx.transpose();  // P H^T of the full-state regression
  if (!kalmanUpdate(Pxz, S, nu)) return ObservationOutcome::kRejected;
  ++counters_.updates;
  return ObservationOutcome::kUpdated;
}

}  // namespace ocslam::estimators
