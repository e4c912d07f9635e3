#include "ocslam/estimators/full_state_ukf.h"

#include <stdexcept>

#include "ocslam/estimators/unscented_transform.h"

namespace ocslam::estimators {

int FullStateUkf::drawSigmaPoints(Workspace& ws) {
  const int N = static_cast<int>(ws.mean.size());
  int jitter = 0;
  ws.llt.compute(ws.scaled);
  if (ws.llt.info() == Eigen::Success)
    ws.L = ws.llt.matrixL();
  else
    jitter = choleskyWithJitter<Eigen::MatrixXd>(ws.scaled, &ws.L);
  ws.X.resize(N, 2 * N + 1);
  ws.X.col(0) = ws.mean;
  for (int i = 0; i < N; ++i) {
    ws.X.col(1 + i) = ws.mean + ws.L.col(i);
    ws.X.col(1 + N + i) = ws.mean - ws.L.col(i);
  }
  return jitter;
}

void FullStateUkf::moments(Workspace& ws, const UnscentedWeights& w, bool cross) {
  const Eigen::Index r = ws.X.cols();
  ws.y_bar = w.w0 * ws.Y.col(0);
  for (Eigen::Index i = 1; i < r; ++i) ws.y_bar += w.wi * ws.Y.col(i);
  ws.Y.colwise() -= ws.y_bar;  // Y becomes dY = Y - y_bar 1^T in place
  ws.dYw = ws.Y;
  ws.dYw.col(0) *= w.w0;
  ws.dYw.rightCols(r - 1) *= w.wi;
  ws.Pyy.noalias() = ws.dYw * ws.Y.transpose();  // the O(n^3) product of the propagation
  if (cross) {
    ws.dX = ws.X;
    ws.dX.colwise() -= ws.X.col(0);  // the sigma points are symmetric about the central point
    ws.Pyx.noalias() = ws.dYw * ws.dX.transpose();
  }
}

void FullStateUkf::propagate(const ControlVec& o, const ControlCov& Q, double dt) {
  advanceDelayedInitialization(o, Q, dt);
  const int n = state_.dim(), no = static_cast<int>(o.size()), N = n + no;
  const UnscentedWeights w = unscentedWeights(N);
  Workspace& ws = propagation_;
  ws.mean.resize(N);
  ws.mean << state_.mean(), o;
  ws.scaled.setZero(N, N);  // (n + kappa) blkdiag(P, Q)
  ws.scaled.topLeftCorner(n, n) = w.scale * state_.cov();
  ws.scaled.bottomRightCorner(no, no) = w.scale * Q;
  if (drawSigmaPoints(ws) > 0) ++counters_.cholesky_jitters;
  ws.Y.resize(n, ws.X.cols());
  for (int i = 0; i < ws.X.cols(); ++i) {
    ws.Y.col(i).head<3>() = motion_->propagate(ws.X.col(i).head<3>(), ws.X.col(i).tail(no), dt);
    ws.Y.col(i).tail(n - 3) = ws.X.col(i).segment(3, n - 3);  // landmarks do not move
  }
  unwrapAngleRows(1u << 2, &ws.Y);
  moments(ws, w, false);  // P_yx is not needed: the new state is y itself
  state_.mean() = ws.y_bar;
  state_.setRobot(state_.robot());
  state_.cov() = ws.Pyy;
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
    // A bearing-only landmark waits in the delayed initialiser until it has parallax; it is
    // then initialised from the synthetic range-bearing z' like a range-bearing landmark.
    const core::Observation* init = initializingObservation(obs);
    if (!init) return ObservationOutcome::kDeferred;
    const core::MeasurementModel& model = initializationModel();
    const int mi = model.dim();
    // Initialisation over [x; z]: the regression points are [x; g(x_R, z)].
    const int N = n + mi;
    const UnscentedWeights w = unscentedWeights(N);
    Workspace& ws = propagation_;  // n + m rather than n + n_o: resized at each initialisation
    ws.mean.resize(N);
    ws.mean << state_.mean(), init->z;
    ws.scaled.setZero(N, N);  // (n + kappa) blkdiag(P, R)
    ws.scaled.topLeftCorner(n, n) = w.scale * state_.cov();
    ws.scaled.bottomRightCorner(mi, mi) = w.scale * init->R;
    if (drawSigmaPoints(ws) > 0) ++counters_.cholesky_jitters;
    ws.Y.resize(n + 2, ws.X.cols());
    for (int i = 0; i < ws.X.cols(); ++i) {
      ws.Y.col(i).head(n) = ws.X.col(i).head(n);
      ws.Y.col(i).tail<2>() = model.inverse(ws.X.col(i).head<3>(), ws.X.col(i).tail(mi));
    }
    unwrapAngleRows(1u << 2, &ws.Y);
    moments(ws, w, false);
    state_.addLandmark(obs.landmark_id, ws.y_bar.tail<2>(), ws.Pyy.bottomLeftCorner(2, n),
                       ws.Pyy.bottomRightCorner<2, 2>());
    state_.mean() = ws.y_bar;
    state_.setRobot(state_.robot());
    state_.cov() = ws.Pyy;
    state_.symmetrize();
    ++counters_.initializations;
    return ObservationOutcome::kInitialized;
  }

  const int li = SlamState::index(slot);
  const UnscentedWeights w = unscentedWeights(n);
  Workspace& ws = update_;
  ws.mean = state_.mean();
  ws.scaled = w.scale * state_.cov();
  if (drawSigmaPoints(ws) > 0) ++counters_.cholesky_jitters;
  ws.Y.resize(m, ws.X.cols());
  for (int i = 0; i < ws.X.cols(); ++i)
    ws.Y.col(i) = measurement_->predict(ws.X.col(i).head<3>(), ws.X.col(i).segment<2>(li));
  unwrapAngleRows(angle_rows, &ws.Y);
  moments(ws, w, true);
  MeasVec z_hat = ws.y_bar;
  for (int r = 0; r < m; ++r)
    if (angle_rows & (1u << r)) z_hat(r) = core::wrapAngle(z_hat(r));
  const MeasCov S = MeasCov(ws.Pyy) + obs.R;  // (21)
  const MeasVec nu = measurement_->difference(obs.z, z_hat);
  if (!passesGate(S, nu)) return ObservationOutcome::kRejected;
  ws.Pxz = ws.Pyx.transpose();  // P H^T of the full-state regression
  if (!kalmanUpdate(ws.Pxz, S, nu)) return ObservationOutcome::kRejected;
  ++counters_.updates;
  return ObservationOutcome::kUpdated;
}

}  // namespace ocslam::estimators
