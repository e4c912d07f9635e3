#include "ocslam/estimators/estimator.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "ocslam/core/chi_square.h"
#include "ocslam/estimators/covariance_propagation.h"
#include "ocslam/models/range_bearing_model.h"

namespace ocslam::estimators {
namespace {

// The O(n) loops of the shared filter step, vectorised for AVX2 / AVX-512 where available
// (see slam_state.cpp: contraction off, so every clone gives the same numbers).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define OCSLAM_VEC_KERNEL \
  __attribute__((target_clones("avx512f", "avx2", "default"), optimize("fp-contract=off")))
#else
#define OCSLAM_VEC_KERNEL
#endif

/// (40) P H^T from the 5 columns of P that H touches: out_r = [c0 c1 c2] h_r + [d0 d1] g_r.
OCSLAM_VEC_KERNEL void productPHt(const double* __restrict c0, const double* __restrict c1,
                                  const double* __restrict c2, const double* __restrict d0,
                                  const double* __restrict d1, int n, const double* h,
                                  double* __restrict out) {
  const double h0 = h[0], h1 = h[1], h2 = h[2], g0 = h[3], g1 = h[4];
  for (int i = 0; i < n; ++i)
    out[i] = c0[i] * h0 + c1[i] * h1 + c2[i] * h2 + d0[i] * g0 + d1[i] * g1;
}

/// W = P H^T L^-T and x += P H^T S^-1 nu for a 2-D measurement (L = [[l00, 0], [l10, l11]],
/// r00 = 1 / l00, r11 = 1 / l11), row by row.
OCSLAM_VEC_KERNEL void gainRows2(const double* __restrict p0, const double* __restrict p1, int n,
                                 double r00, double l10, double r11, double nu0, double nu1,
                                 double* __restrict w0, double* __restrict w1,
                                 double* __restrict x) {
  for (int i = 0; i < n; ++i) {
    const double a = p0[i] * r00;
    const double b = (p1[i] - l10 * a) * r11;
    const double kb = b * r11;
    const double ka = (a - l10 * kb) * r00;
    w0[i] = a;
    w1[i] = b;
    x[i] += ka * nu0 + kb * nu1;
  }
}

OCSLAM_VEC_KERNEL void gainRows1(const double* __restrict p0, int n, double r00, double nu0,
                                 double* __restrict w0, double* __restrict x) {
  for (int i = 0; i < n; ++i) {
    const double a = p0[i] * r00;
    w0[i] = a;
    x[i] += (a * r00) * nu0;
  }
}

/// (32) rows 3..n-1 of the robot's three columns: [c0 c1 c2] <- [c0 c1 c2] F^T.
OCSLAM_VEC_KERNEL void crossColumns(double* __restrict c0, double* __restrict c1,
                                    double* __restrict c2, int n, const double* F) {
  const double f00 = F[0], f10 = F[1], f20 = F[2], f01 = F[3], f11 = F[4], f21 = F[5], f02 = F[6],
               f12 = F[7], f22 = F[8];  // column-major
  for (int i = 3; i < n; ++i) {
    const double a = c0[i], b = c1[i], c = c2[i];
    c0[i] = f00 * a + f01 * b + f02 * c;
    c1[i] = f10 * a + f11 * b + f12 * c;
    c2[i] = f20 * a + f21 * b + f22 * c;
  }
}

/// Recording::landmarkCount() (the distinct ids) with one sort instead of a node-based set.
int distinctLandmarkIds(const core::Recording& recording) {
  std::vector<int> ids;
  for (const core::Step& s : recording.steps)
    for (const core::Observation& o : s.observations) ids.push_back(o.landmark_id);
  std::sort(ids.begin(), ids.end());
  return static_cast<int>(std::unique(ids.begin(), ids.end()) - ids.begin());
}

}  // namespace

void Estimator::reset(const core::Recording& recording) {
  if (!recording.motion || !recording.measurement)
    throw std::invalid_argument("recording has no motion or measurement model");
  motion_ = recording.motion;
  measurement_ = recording.measurement;
  if (measurement_->invertible()) {
    init_model_ = measurement_;
  } else {
    if (measurement_->dim() != 1 || !measurement_->isAngle(0))
      throw std::invalid_argument("delayed initialisation needs a bearing-only model, not '" +
                                  measurement_->name() + "'");
    init_model_ = std::make_shared<models::RangeBearingModel>();
  }
  truth_poses_ = recording.hasTruth() ? &recording.truth : nullptr;
  truth_landmarks_ = &recording.truth_landmarks;
  if (needsTruth() && !truth_poses_)
    throw std::invalid_argument(name() + " needs a recording with TRUTH lines");
  int reserve = options_.reserve_landmarks;
  if (reserve <= 0) reserve = distinctLandmarkIds(recording);
  state_ = SlamState(recording.start, recording.start_cov, reserve);
  step_ = 0;
  counters_ = EstimatorCounters{};
  jacobian_log_.clear();
  delayed_ = DelayedInitializer(options_.delayed_init);
  delayed_.reset(reserve);
  reserved_landmarks_ = std::max(reserve, 8);
  const int cap = 3 + 2 * reserved_landmarks_;
  W_buffer_.resize((cap + 7) / 8 * 8 + 8, kMaxMeasurementDim);
}

const core::Observation* Estimator::initializingObservation(const core::Observation& obs) {
  if (measurement_->invertible()) return &obs;
  if (delayed_.offer(obs, &synthetic_)) return &synthetic_;
  ++counters_.deferred;
  return nullptr;
}

FramePrediction Estimator::predictNextFrame(const ControlVec& o, const ControlCov& Q,
                                            double dt) const {
  FramePrediction next;
  next.landmarks = &state_;
  RobotPrediction& robot = next.robot;
  const core::Pose2 x = state_.robot();
  robot.x = motion_->propagate(x, o, dt);
  robot.Phi = core::MotionModel::robotJacobian(x.head<2>(), robot.x.head<2>());
  const ControlJac G = motion_->noiseJacobian(x(2), o, dt);
  robot.P_RR = propagateRobotCovariance(robot.Phi, state_.robotCov(), G, Q);  // (33)
  return next;
}

void Estimator::advanceDelayedInitialization(const ControlVec& o, const ControlCov& Q, double dt) {
  if (!measurement_->invertible()) delayed_.propagate(*motion_, o, Q, dt);
}

bool Estimator::passesGate(const MeasCov& S, const MeasVec& nu) {
  if (!options_.gate) return true;
  const double d2 = nu.dot(S.ldlt().solve(nu));
  const double threshold =
      core::chiSquareQuantile(options_.gate_probability, static_cast<double>(nu.size()));
  if (d2 > threshold) {
    ++counters_.outliers_rejected;
    return false;
  }
  return true;
}

bool Estimator::kalmanUpdate(const Eigen::Ref<const Eigen::MatrixXd>& PHt, const MeasCov& S,
                             const MeasVec& nu) {
  const int n = state_.dim(), m = static_cast<int>(nu.size());
  if (m < 1 || m > 2) throw std::logic_error("kalmanUpdate: measurement dimension must be 1 or 2");
  // S = L L^T, L = [[l00, 0], [l10, l11]] (Eigen::LLT's algorithm, written out for m <= 2; a
  // non-positive pivot means S is not positive definite).
  const double s00 = S(0, 0);
  if (s00 <= 0) return false;
  const double l00 = std::sqrt(s00);
  double l10 = 0, l11 = 1;
  if (m == 2) {
    l10 = S(1, 0) / l00;
    const double d = S(1, 1) - l10 * l10;
    if (d <= 0) return false;
    l11 = std::sqrt(d);
  }
  // W's columns start on 64-byte boundaries too (rows a multiple of 8, an aligning offset).
  if (W_buffer_.rows() < n + 8) W_buffer_.resize((2 * n + 7) / 8 * 8 + 8, kMaxMeasurementDim);
  // Row by row (one pass over P H^T): W = P H^T L^-T, K = W L^-1 = P H^T S^-1 (22) (Eigen's
  // forward and back substitutions, in the same order), x += K nu (23).
  const Eigen::Index ldp = PHt.outerStride(), ldw = W_buffer_.outerStride();
  const double* p0 = PHt.data();
  const double* p1 = p0 + ldp;
  const auto w_addr = reinterpret_cast<std::uintptr_t>(W_buffer_.data());
  double* w0 = W_buffer_.data() + ((64 - w_addr % 64) % 64) / sizeof(double);
  double* w1 = w0 + ldw;
  double* x = state_.mean().data();
  const double nu0 = nu(0), nu1 = m == 2 ? nu(1) : 0.0;
  // Multiplications by the reciprocal pivots instead of divisions (they differ in the last bit).
  const double r00 = 1.0 / l00, r11 = 1.0 / l11;
  if (m == 2)
    gainRows2(p0, p1, n, r00, l10, r11, nu0, nu1, w0, w1, x);
  else
    gainRows1(p0, n, r00, nu0, w0, x);
  state_.setRobot(state_.robot());  // wraps the heading
  // P -= K S K^T = W W^T (24): a symmetric rank-m update of both triangles in one pass; it keeps
  // P exactly symmetric.
  symmetricDowndate(state_.cov().data(), state_.cov().outerStride(), n, w0, ldw, m);
  return true;
}

MeasCov LandmarkFilter::innovationCovariance(int slot, const MeasJacRobot& H_R,
                                             const MeasJacLandmark& H_L, const MeasCov& R) const {
  const int li = SlamState::index(slot);
  const auto P = state_.cov();
  // (22) with H = [H_R 0 ... H_L ... 0]: the four blocks of P that H touches.
  return H_R * P.topLeftCorner<3, 3>() * H_R.transpose() +
         H_R * P.block<3, 2>(0, li) * H_L.transpose() +
         H_L * P.block<2, 3>(li, 0) * H_R.transpose() +
         H_L * P.block<2, 2>(li, li) * H_L.transpose() + R;
}

void LandmarkFilter::initializationFromJacobians(const MeasCov& R,
                                                 InitializationLinearization* lin) const {
  const Eigen::Matrix2d H_L_inv = Eigen::Matrix2d(lin->H_L).inverse();
  lin->A_x = -H_L_inv * lin->H_R;
  const Eigen::Matrix2d inner =
      lin->H_R * state_.robotCov() * lin->H_R.transpose() + Eigen::Matrix2d(R);
  lin->P_LL = H_L_inv * inner * H_L_inv.transpose();
}

void LandmarkFilter::reset(const core::Recording& recording) {
  Estimator::reset(recording);
  PHt_buffer_.resize(3 + 2 * reservedLandmarks(), kMaxMeasurementDim);
}

void LandmarkFilter::propagate(const ControlVec& o, const ControlCov& Q, double dt) {
  advanceDelayedInitialization(o, Q, dt);
  const PropagationLinearization lin = linearizePropagation(o, Q, dt);
  const int n = state_.dim();
  auto P = state_.cov();
  if (n > 3) {
    // (32) P_LR <- P_LR Phi_R^T on the robot's three (contiguous) columns, then copied onto
    // P_RL, so P stays exactly symmetric.
    const Eigen::Index ld = P.outerStride();
    double* c0 = P.data();
    double* c1 = c0 + ld;
    double* c2 = c1 + ld;
    crossColumns(c0, c1, c2, n, lin.Phi_R.data());
    for (int i = 3; i < n; ++i) {
      double* row = c0 + i * ld;  // P(0..2, i)
      row[0] = c0[i];
      row[1] = c1[i];
      row[2] = c2[i];
    }
  }
  P.topLeftCorner<3, 3>() = 0.5 * (lin.P_RR + lin.P_RR.transpose());  // (33)
  state_.setRobot(lin.x_R);
  ++step_;
  ++counters_.propagations;
  if (options().log_jacobians) {
    JacobianRecord rec;
    rec.propagation = true;
    rec.step = step_ - 1;
    rec.Phi_R = lin.Phi_R;
    logJacobian(rec);
  }
  afterPropagation(lin);
}

ObservationOutcome LandmarkFilter::observe(const core::Observation& obs) {
  const int slot = state_.slotOf(obs.landmark_id);
  if (obs.landmark_id < 0) return ObservationOutcome::kSkipped;
  if (slot < 0) {
    // First sight: initialise (42)-(51); the measurement is not also used as an update. A
    // bearing-only landmark waits in the delayed initialiser until it has parallax.
    const core::Observation* init = initializingObservation(obs);
    if (!init) return ObservationOutcome::kDeferred;
    const InitializationLinearization lin = linearizeInitialization(*init);
    // (49)-(50) P_Lx = A_x P_Rx, formed in place.
    const int new_slot = state_.addLandmarkFromRobot(obs.landmark_id, lin.p_L, lin.A_x, lin.P_LL);
    ++counters_.initializations;
    if (options().log_jacobians) {
      JacobianRecord rec;
      rec.step = step_;
      rec.slot = new_slot;
      rec.initialization = true;
      rec.H_R = lin.H_R;
      rec.H_L = lin.H_L;
      logJacobian(rec);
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
  // P H^T touches only the 5 non-zero columns of H (40): one pass over them.
  if (PHt_buffer_.rows() < n) PHt_buffer_.resize(2 * n, kMaxMeasurementDim);
  auto PHt = PHt_buffer_.topLeftCorner(n, m);
  {
    const Eigen::Index ld = P.outerStride();
    const double* c0 = P.data();
    const double* c1 = c0 + ld;
    const double* c2 = c1 + ld;
    const double* d0 = c0 + li * ld;
    const double* d1 = d0 + ld;
    for (int r = 0; r < m; ++r) {
      const double h[5] = {lin.H_R(r, 0), lin.H_R(r, 1), lin.H_R(r, 2), lin.H_L(r, 0),
                           lin.H_L(r, 1)};
      productPHt(c0, c1, c2, d0, d1, n, h, PHt.col(r).data());
    }
  }
  if (!kalmanUpdate(PHt, lin.S, nu)) return ObservationOutcome::kRejected;
  ++counters_.updates;
  if (options().log_jacobians) {
    JacobianRecord rec;
    rec.step = step_;
    rec.slot = slot;
    rec.H_R = lin.H_R;
    rec.H_L = lin.H_L;
    logJacobian(rec);
  }
  return ObservationOutcome::kUpdated;
}

}  // namespace ocslam::estimators
