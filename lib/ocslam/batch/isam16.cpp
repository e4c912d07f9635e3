#include "ocslam/batch/isam16.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "ocslam/batch/isam_gauss_newton.h"
#include "ocslam/batch/isam_graph.h"
#include "ocslam/batch/isam_marginal_update.h"
#include "ocslam/core/angles.h"
#include "ocslam/core/cpu_clock.h"

namespace ocslam::batch {

using estimators::EstimatorOptions;
using estimators::ObservationOutcome;
using estimators::SlamState;

namespace {

/// The whitened innovation of the measurement row `l`, linearised at lin, at the current
/// estimate: -r(lin) - J (estimate [-] lin), the heading difference wrapped (what the gate reads).
MeasVec innovationAtEstimate(const IsamGraph& g, const IsamGraph::Linearization& l, int vr,
                             int vl) {
  const IsamGraph::Var& pose = g.vars[vr];
  const IsamGraph::Var& landmark = g.vars[vl];
  double dR[3], dL[2];
  for (int c = 0; c < 3; ++c) dR[c] = g.storage[pose.offset + c] - g.lin[pose.offset + c];
  dR[2] = core::wrapAngle(dR[2]);
  for (int c = 0; c < 2; ++c) dL[c] = g.storage[landmark.offset + c] - g.lin[landmark.offset + c];
  MeasVec nu(2);
  for (int i = 0; i < 2; ++i) {
    double s = -l.r[i];
    for (int c = 0; c < 3; ++c) s -= l.J[0][i * 3 + c] * dR[c];
    for (int c = 0; c < 2; ++c) s -= l.J[1][i * 2 + c] * dL[c];
    nu(i) = s;
  }
  return nu;
}

}  // namespace

Isam16::Isam16(EstimatorOptions options, Isam16Options isam) : Estimator(options), isam_(isam) {
  validate(isam_);
  step_options_.factorization = isam_.factorization;
  step_options_.lateral_sigma = isam_.lateral_sigma;
}

Isam16::~Isam16() = default;

void Isam16::stop() {
  stopped_ = true;
  state_.setRobot(core::Pose2::Constant(std::numeric_limits<double>::quiet_NaN()));
}

void Isam16::reset(const core::Recording& recording) {
  Estimator::reset(recording);
  isam_counters_ = Isam16Counters{};
  step_counters_ = IsamLikeCounters{};
  stopped_ = false;
  solution_current_ = true;
  graph_ = std::make_unique<IsamGraph>();
  IsamGraph& g = *graph_;
  // 1. An empty graph of the recording's measurement kind (throws for bearing-only), no KNOWN
  // priors; pose 0 is never held: it has iSAM's prior.
  g.reset(recording, isam_.lateral_sigma, 0.0, &no_known_landmarks_);
  g.first_fixed = false;
  // 2. Pose 0 at START with the prior of iSAM's loader, W = s I, its row into R. Its marginal
  // is (W^T W)^-1 = I / s^2.
  const double x0[3] = {recording.start(0), recording.start(1),
                        core::wrapAngle(recording.start(2))};
  const int v0 = g.addVariable(x0, 3, false);
  const double s = isam_.pose0_sqrt_information;
  std::unique_ptr<ceres::CostFunction> prior =
      g.startPrior(core::Pose2(x0[0], x0[1], x0[2]), s * Eigen::Matrix3d::Identity());
  const ceres::CostFunction* start = prior.get();
  const int f = g.addFactor(std::move(prior), v0);
  IsamGraph::Linearization l;
  g.linearizeAtLinearizationPoint(start, v0, -1, &l);
  g.eliminateAtLinearizationPoint(g.factors[f], l);
  isam_counters_.givens_rows += 3;
  state_.setRobot(core::Pose2(x0[0], x0[1], x0[2]));
  state_.cov().topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() / (s * s);
  // Step 0 is a batch step (0 % mod_batch == 0), taken at the starting values, where every row
  // of step 0 is linearised anyway: its Gauss-Newton step is the solve of those rows, which
  // observe() does.
}

void Isam16::propagate(const ControlVec& o, const ControlCov& Q, double dt) {
  IsamGraph& g = *graph_;
  const int k = step_ + 1;
  const core::Pose2 x_prev = state_.robot();
  const core::Pose2 x_start = motion_->propagate(x_prev, o, dt);
  ++step_;
  ++counters_.propagations;
  if (stopped_ || !x_start.allFinite()) {
    // Not finite: R would only carry NaN. The estimator stops; its state stays non-finite, so
    // the replay's health check reports the run as failed.
    stop();
    return;
  }
  const bool batch = batchStepAt(k);
  // 1. The estimates of every variable where the next batch step will read them: iSAM solves
  // every variable at the end of each solving step. With mod_solve 1 that is R's solution when
  // a batch step comes (no row entered R since the last solve), so it is formed only then; with
  // mod_solve > 1 it is formed at the end of every solving step, since later steps add rows
  // without solving.
  if (isam_.mod_solve == 1 ? batch : solvesAt(k - 1)) solveEveryVariable();
  // 2. The new pose at its starting value, the previous pose's estimate composed with the
  // odometry, which is its linearisation point; its odometry factor.
  const int vi = g.pose_var.back();
  const double xs[3] = {x_start(0), x_start(1), x_start(2)};
  const int vj = g.addVariable(xs, 3, false);
  std::unique_ptr<ceres::CostFunction> cost =
      g.odometry(*motion_, o, Q, dt, isam_.lateral_sigma,
                 "isam-1.6: odometry covariance of step " + std::to_string(k - 1));
  const ceres::CostFunction* odometry = cost.get();
  const int f = g.addFactor(std::move(cost), vi, vj);
  // 3. A batch step: every factor, this odometry factor too, relinearised at the estimate.
  if (batch) {
    batchStep();
    return;
  }
  // 4. Otherwise the odometry rows at the linearisation points (the old pose's lin, the new
  // pose's starting value) into R by Givens rotations.
  double t0 = core::threadCpuSeconds();
  IsamGraph::Linearization l;
  if (!g.linearizeAtLinearizationPoint(odometry, vi, vj, &l)) {
    stop();
    return;
  }
  g.eliminateAtLinearizationPoint(g.factors[f], l);
  isam_counters_.givens_rows += 3;
  double t1 = core::threadCpuSeconds();
  isam_counters_.givens_cpu_s += t1 - t0;
  // 5. The marginal of [new pose; landmarks] after the same rows, the old pose marginalised:
  // (32)-(33) with the rows' whitened Jacobians.
  propagateMarginal(l, false, &state_);
  t0 = core::threadCpuSeconds();
  isam_counters_.covariance_cpu_s += t0 - t1;
  // 6. The estimate: solved (the rows leave the landmarks' solution as it was), or the starting
  // value.
  if (solvesAt(k)) solveState(true);
  const double* x = g.value(vj);
  state_.setRobot(core::Pose2(x[0], x[1], x[2]));
  isam_counters_.back_substitution_cpu_s += core::threadCpuSeconds() - t0;
  isam_counters_.max_tail = std::max(isam_counters_.max_tail, g.R.tailSize());
  isam_counters_.max_nonzeros = std::max(isam_counters_.max_nonzeros, g.R.nonZeros());
}

ObservationOutcome Isam16::observe(const core::Observation& obs) {
  if (stopped_ || obs.landmark_id < 0) return ObservationOutcome::kSkipped;
  if (obs.z.size() != 2 || obs.R.rows() != 2 || obs.R.cols() != 2)
    throw std::invalid_argument("isam-1.6: observation is not 2-D");
  IsamGraph& g = *graph_;
  double t0 = core::threadCpuSeconds();
  const int vr = g.pose_var.back();
  int slot = state_.slotOf(obs.landmark_id);
  const bool init = slot < 0;
  // 1. The measurement factor (owned here until the graph takes it in step 4).
  std::unique_ptr<ceres::CostFunction> cost =
      g.measurement(Eigen::Vector2d(obs.z), Eigen::Matrix2d(obs.R));
  // 2. Its landmark: a new one at the pose's starting value (its linearisation point this step)
  // composed with the measurement, (42), which is its own starting value and linearisation
  // point; or an existing one.
  int vl = -1;
  Eigen::Vector2d p_L = Eigen::Vector2d::Zero();
  if (init) {
    const double* x = g.lin.data() + g.vars[vr].offset;
    p_L = measurement_->inverse(core::Pose2(x[0], x[1], x[2]), obs.z);
    vl = g.addVariable(p_L.data(), 2, false);
  } else {
    vl = g.landmark_var[slot];
  }
  // 3. The rows at the linearisation points.
  IsamGraph::Linearization l;
  if (!g.linearizeAtLinearizationPoint(cost.get(), vr, vl, &l)) {
    if (init) throw std::runtime_error("isam-1.6: a new landmark's measurement is not finite");
    return ObservationOutcome::kRejected;
  }
  double t1 = core::threadCpuSeconds();
  isam_counters_.givens_cpu_s += t1 - t0;
  // 4. The marginal after the rows: (21)-(24) with the whitened H (unit noise), gated on the
  // row's innovation at the current estimate; for a new landmark the augmentation (49)-(51).
  // The mean is R's solution (step 6), so the Kalman form only updates the covariance.
  if (!init) {
    const MeasCov S = measurementInnovation(state_, slot, l, &PHt_buffer_);
    if (!passesGate(S, innovationAtEstimate(g, l, vr, vl))) {
      isam_counters_.covariance_cpu_s += core::threadCpuSeconds() - t1;
      return ObservationOutcome::kRejected;
    }
    if (!kalmanUpdate(PHt_buffer_.topRows(state_.dim()).leftCols(2), S, MeasVec::Zero(2)))
      throw std::runtime_error("isam-1.6: innovation covariance is not positive definite");
  } else {
    Eigen::Matrix<double, 2, 3> A_x;
    Eigen::Matrix2d P_LL;
    newLandmarkMarginal(state_, l, &A_x, &P_LL);
    slot = state_.addLandmarkFromRobot(obs.landmark_id, p_L, A_x, P_LL);
  }
  t0 = core::threadCpuSeconds();
  isam_counters_.covariance_cpu_s += t0 - t1;
  // 5. The rows into the graph and into R (Givens rotations).
  g.eliminateAtLinearizationPoint(g.factors[g.addFactor(std::move(cost), vr, vl)], l);
  isam_counters_.givens_rows += 2;
  solution_current_ = false;
  t1 = core::threadCpuSeconds();
  isam_counters_.givens_cpu_s += t1 - t0;
  // 6. The estimate by back substitution when this step solves (else a new landmark stays at its
  // starting value, the rest where it was).
  if (solvesAt(step_)) solveState(false);
  isam_counters_.back_substitution_cpu_s += core::threadCpuSeconds() - t1;
  if (init) {
    ++counters_.initializations;
    return ObservationOutcome::kInitialized;
  }
  ++counters_.updates;
  return ObservationOutcome::kUpdated;
}

void Isam16::solveEveryVariable() {
  IsamGraph& g = *graph_;
  const double t0 = core::threadCpuSeconds();
  g.R.solveAll(&g.delta);
  g.applyDeltaAll();
  ++isam_counters_.full_back_substitutions;
  solution_current_ = true;
  isam_counters_.back_substitution_cpu_s += core::threadCpuSeconds() - t0;
}

void Isam16::solveState(bool newest_only) {
  IsamGraph& g = *graph_;
  const int vr = g.pose_var.back();
  if (newest_only && solution_current_) {
    g.R.solveNewestGroup(&g.delta);
  } else {
    g.R.solveTrailing(g.vars[vr].col, &g.delta);
    for (int s = 0; s < state_.landmarkCount(); ++s) {
      const int v = g.landmark_var[s];
      g.applyDelta(v);
      state_.mean().segment<2>(SlamState::index(s)) = Eigen::Map<const Eigen::Vector2d>(g.value(v));
    }
  }
  ++isam_counters_.back_substitutions;
  solution_current_ = true;
  g.applyDelta(vr);
  const double* x = g.value(vr);
  state_.setRobot(core::Pose2(x[0], x[1], x[2]));
}

void Isam16::batchStep() {
  IsamGraph& g = *graph_;
  // 1. A non-finite estimate (a run that has already diverged) is never factorised: the
  // estimator stops, and the replay's health check reports the run as failed.
  if (!std::all_of(g.storage.begin(), g.storage.end(), [](double x) { return std::isfinite(x); })) {
    stop();
    return;
  }
  const double t0 = core::threadCpuSeconds();
  // 2. Every factor at the current estimate, which becomes the linearisation point; reorder;
  // exactly one Gauss-Newton step, R its factor, every estimate lin [+] step.
  const IsamSolveOutcome outcome = IsamGaussNewton(&g, step_options_, &step_counters_).singleStep();
  const double t1 = core::threadCpuSeconds();
  isam_counters_.batch_cpu_s += t1 - t0;
  if (outcome == IsamSolveOutcome::kFailed) {
    stop();
    return;
  }
  ++isam_counters_.batch_steps;
  isam_counters_.batch_steps_at.push_back(step_);
  isam_counters_.cholesky_factorizations = step_counters_.cholesky_factorizations;
  solution_current_ = true;
  // 3. The state: the newest pose and the landmarks at the new estimate ...
  const double* x = g.newestPose();
  state_.setRobot(core::Pose2(x[0], x[1], x[2]));
  for (int s = 0; s < state_.landmarkCount(); ++s)
    state_.mean().segment<2>(SlamState::index(s)) =
        Eigen::Map<const Eigen::Vector2d>(g.value(g.landmark_var[s]));
  // 4. ... and their joint marginal, recovered from R's tail.
  if (!recoverStateMarginal(g, &state_)) ++isam_counters_.covariance_failures;
  isam_counters_.covariance_cpu_s += core::threadCpuSeconds() - t1;
  isam_counters_.max_tail = std::max(isam_counters_.max_tail, g.R.tailSize());
  isam_counters_.max_nonzeros = std::max(isam_counters_.max_nonzeros, g.R.nonZeros());
}

std::vector<std::pair<std::string, double>> Isam16::workCounters() const {
  const Isam16Counters& c = isam_counters_;
  return {{"batch_steps", c.batch_steps},
          {"cholesky_factorizations", c.cholesky_factorizations},
          {"covariance_failures", c.covariance_failures},
          {"givens_rows", static_cast<double>(c.givens_rows)},
          {"back_substitutions", static_cast<double>(c.back_substitutions)},
          {"full_back_substitutions", static_cast<double>(c.full_back_substitutions)},
          {"max_tail", c.max_tail},
          {"max_nonzeros", static_cast<double>(c.max_nonzeros)},
          {"batch_cpu_s", c.batch_cpu_s},
          {"givens_cpu_s", c.givens_cpu_s},
          {"back_substitution_cpu_s", c.back_substitution_cpu_s},
          {"covariance_cpu_s", c.covariance_cpu_s}};
}

std::optional<estimators::CpuSplit> Isam16::cpuSplit() const {
  estimators::CpuSplit split;
  split.batch_s = isam_counters_.batch_cpu_s;
  split.covariance_s = isam_counters_.covariance_cpu_s;
  return split;
}

}  // namespace ocslam::batch
