#include "ocslam/batch/isam_like.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "ocslam/batch/covariance_recovery.h"
#include "ocslam/batch/isam_gauss_newton.h"
#include "ocslam/batch/isam_graph.h"
#include "ocslam/batch/isam_marginal_update.h"
#include "ocslam/core/angles.h"
#include "ocslam/core/cpu_clock.h"

namespace ocslam::batch {

using estimators::EstimatorOptions;
using estimators::ObservationOutcome;
using estimators::SlamState;

IsamLike::IsamLike(EstimatorOptions options, IsamLikeOptions isam)
    : Estimator(options), isam_(isam) {
  validate(isam_);
}

IsamLike::~IsamLike() = default;

void IsamLike::stop() {
  stopped_ = true;
  state_.setRobot(core::Pose2::Constant(std::numeric_limits<double>::quiet_NaN()));
}

void IsamLike::reset(const core::Recording& recording) {
  Estimator::reset(recording);
  isam_counters_ = IsamLikeCounters{};
  stopped_ = false;
  counted_steps_ = 0;
  informative_ = false;
  graph_ = std::make_unique<IsamGraph>();
  IsamGraph& g = *graph_;
  // 1. An empty graph of the recording's measurement kind (throws for bearing-only).
  g.reset(recording, isam_.lateral_sigma, isam_.tiny_start_sigma,
          isam_.use_known_priors ? &recording.known : &no_known_landmarks_);
  // 2. Pose 0 at START: START's prior, or held at START (the batch MAP's Gauge::kAuto).
  const double x0[3] = {recording.start(0), recording.start(1),
                        core::wrapAngle(recording.start(2))};
  const int v0 = g.addVariable(x0, 3, g.first_fixed);
  if (!g.first_fixed) {
    std::unique_ptr<ceres::CostFunction> prior = g.startPrior(recording);
    const ceres::CostFunction* start = prior.get();
    const int f = g.addFactor(std::move(prior), v0);
    IsamGraph::Linearization l;
    g.linearize(start, v0, -1, &l);
    g.eliminate(g.factors[f], l);
    ++isam_counters_.givens_rows;
  }
  state_.setRobot(core::Pose2(x0[0], x0[1], x0[2]));
}

void IsamLike::propagate(const ControlVec& o, const ControlCov& Q, double dt) {
  IsamGraph& g = *graph_;
  const core::Pose2 x_prev = state_.robot();
  const core::Pose2 x_new = motion_->propagate(x_prev, o, dt);
  if (stopped_ || !x_new.allFinite()) {
    // The estimate is no longer finite: Ceres would abort the process on such a parameter
    // (docs/reliability.md), and R would only carry NaN. The smoother stops; its state stays
    // non-finite, so the replay's health check reports the run as failed.
    stop();
    ++step_;
    ++counters_.propagations;
    return;
  }
  // 1. The new pose enters at the end of the ordering, at the motion model's prediction, where
  // the odometry residual is zero: the solution of every older variable is unchanged.
  const int vi = g.pose_var.back();
  const double xp[3] = {x_prev(0), x_prev(1), x_prev(2)};
  g.setEstimate(vi, xp);
  const double xn[3] = {x_new(0), x_new(1), x_new(2)};
  const int vj = g.addVariable(xn, 3, false);
  // 2. The odometry factor, linearised there and eliminated into R by Givens rotations.
  std::unique_ptr<ceres::CostFunction> cost =
      g.odometry(*motion_, o, Q, dt, isam_.lateral_sigma,
                 "isam-like: odometry covariance of step " + std::to_string(step_));
  const ceres::CostFunction* odometry = cost.get();
  const int f = g.addFactor(std::move(cost), vi, vj);
  IsamGraph::Linearization l;
  if (!g.linearize(odometry, vi, vj, &l)) {
    stop();
    ++step_;
    ++counters_.propagations;
    return;
  }
  g.eliminate(g.factors[f], l);
  isam_counters_.givens_rows += 3;
  // 3. The newest pose by back substitution of its rows, with the landmarks' solution, which
  // the odometry row does not change: the state's (the Kalman form of the same rows keeps them
  // R's).
  for (int s = 0; s < state_.landmarkCount(); ++s) {
    const Eigen::Vector2d p_L = state_.landmark(s);
    g.setEstimate(g.landmark_var[s], p_L.data());
  }
  g.R.solveNewestGroup(&g.delta);
  ++isam_counters_.back_substitutions;
  g.applyDelta(vj);
  isam_counters_.max_tail = std::max(isam_counters_.max_tail, g.R.tailSize());
  ++step_;
  ++counters_.propagations;
  // 4. The joint marginal of [newest pose; landmarks] after the same row, the old pose
  // marginalised: (32)-(33) with the factor's whitened Jacobians.
  propagateMarginal(l, g.vars[vi].col < 0, &state_);
  const double* x = g.newestPose();
  state_.setRobot(core::Pose2(x[0], x[1], x[2]));

  // 5. A batch step once batch_every counted steps or max_period steps have passed, or (with
  // fill_factor) once R's tail has filled in.
  if (!isam_.count_informative_steps || informative_) ++counted_steps_;
  informative_ = false;
  isam_counters_.max_nonzeros = std::max(isam_counters_.max_nonzeros, g.R.nonZeros());
  const bool periodic = counted_steps_ >= isam_.batch_every ||
                        step_ - isam_counters_.last_batch_step >= isam_.max_period;
  const long long at_factorization = g.R.tailNonZerosAtFactorization();
  const bool fill = isam_.fill_factor > 0 && at_factorization > 0 &&
                    static_cast<double>(g.R.tailNonZeros()) >
                        isam_.fill_factor * static_cast<double>(at_factorization);
  if (periodic || fill) {
    if (!periodic) ++isam_counters_.fill_batch_steps;
    counted_steps_ = 0;
    isam_counters_.last_batch_step = step_;
    batchStep();
  }
}

ObservationOutcome IsamLike::observe(const core::Observation& obs) {
  if (stopped_ || obs.landmark_id < 0) return ObservationOutcome::kSkipped;
  if (obs.z.size() != 2 || obs.R.rows() != 2 || obs.R.cols() != 2)
    throw std::invalid_argument("isam-like: observation is not 2-D");
  IsamGraph& g = *graph_;
  const core::Pose2 x_R = state_.robot();
  int slot = state_.slotOf(obs.landmark_id);
  const bool init = slot < 0;
  // 1. The measurement factor (owned here until the graph takes it in step 5).
  std::unique_ptr<ceres::CostFunction> cost =
      g.measurement(Eigen::Vector2d(obs.z), Eigen::Matrix2d(obs.R));
  const int vr = g.pose_var.back();
  int vl = -1;
  // 2. Its landmark: a new one at p_L = g(x_R, z) (42), at the end of the ordering, or an
  // existing one at the state's estimate.
  if (init) {
    const Eigen::Vector2d p_L = measurement_->inverse(x_R, obs.z);
    const auto it = g.known_landmarks->find(obs.landmark_id);
    if (it != g.known_landmarks->end() && !(it->second.sigma > 0.0))
      throw std::invalid_argument("isam-like: KNOWN landmark " + std::to_string(obs.landmark_id) +
                                  " has a non-positive sigma");
    vl = g.addVariable(p_L.data(), 2, false);
  } else {
    vl = g.landmark_var[slot];
    const Eigen::Vector2d p_L = state_.landmark(slot);
    g.setEstimate(vl, p_L.data());
  }
  // 3. The row, linearised at the state's estimate.
  const double xr[3] = {x_R(0), x_R(1), x_R(2)};
  g.setEstimate(vr, xr);
  IsamGraph::Linearization l;
  if (!g.linearize(cost.get(), vr, vl, &l)) {
    if (init) throw std::runtime_error("isam-like: a new landmark's measurement is not finite");
    return ObservationOutcome::kRejected;
  }
  const MeasVec nu = whitenedInnovation(l);
  // 4. The marginal after the row: the update (21)-(24) with the whitened H = [H_R H_L] (unit
  // noise), gated on the same whitened innovation; for a new landmark the augmentation
  // (49)-(51): it is exactly determined by this row.
  if (!init) {
    const MeasCov S = measurementInnovation(state_, slot, l, &PHt_buffer_);
    if (!passesGate(S, nu)) return ObservationOutcome::kRejected;
    if (!kalmanUpdate(PHt_buffer_.topRows(state_.dim()).leftCols(2), S, nu))
      throw std::runtime_error("isam-like: innovation covariance is not positive definite");
  } else {
    Eigen::Matrix<double, 2, 3> A_x;
    Eigen::Matrix2d P_LL;
    newLandmarkMarginal(state_, l, &A_x, &P_LL);
    const double* p = g.value(vl);
    slot = state_.addLandmarkFromRobot(obs.landmark_id, Eigen::Vector2d(p[0], p[1]), A_x, P_LL);
  }
  // 5. The row into the graph and into R (Givens rotations).
  g.eliminate(g.factors[g.addFactor(std::move(cost), vr, vl)], l);
  isam_counters_.givens_rows += 2;
  informative_ = true;

  // 6. With use_known_priors, a new KNOWN landmark's prior: its row, its Kalman form, into R.
  if (init) {
    const auto it = g.known_landmarks->find(obs.landmark_id);
    if (it != g.known_landmarks->end()) {
      std::unique_ptr<ceres::CostFunction> prior = g.knownPrior(it->second);
      IsamGraph::Linearization lp;
      if (!g.linearize(prior.get(), vl, -1, &lp))
        throw std::runtime_error("isam-like: a KNOWN prior is not finite");
      const MeasCov S = priorInnovation(state_, slot, lp, &PHt_buffer_);
      const MeasVec nu_k = whitenedInnovation(lp);
      if (!kalmanUpdate(PHt_buffer_.topRows(state_.dim()).leftCols(2), S, nu_k))
        throw std::runtime_error("isam-like: KNOWN prior covariance is not positive definite");
      g.eliminate(g.factors[g.addFactor(std::move(prior), vl)], lp);
      isam_counters_.givens_rows += 2;
    }
  }
  // No back substitution: the state's mean, updated by the Kalman form of the same rows above,
  // is R's solution for the newest pose and the landmarks (to rounding); the older poses since
  // the last batch step are solved only at the next one.
  if (init) {
    ++counters_.initializations;
    return ObservationOutcome::kInitialized;
  }
  ++counters_.updates;
  return ObservationOutcome::kUpdated;
}

void IsamLike::batchStep() {
  IsamGraph& g = *graph_;
  // 1. A non-finite estimate (a run that has already diverged) must never reach Ceres, which
  // aborts the process on a non-finite parameter (docs/reliability.md). The state stays as it
  // is, so the replay's health check reports the run as failed, and no batch step happens.
  if (stopped_ || !state_.mean().allFinite() || !state_.cov().allFinite()) {
    stopped_ = true;
    ++isam_counters_.skipped_solves;
    return;
  }
  const double t0 = core::threadCpuSeconds();
  // 2. Every variable at the current solution of R (the head's too).
  g.R.solveAll(&g.delta);
  g.applyDeltaAll();
  if (!std::all_of(g.storage.begin(), g.storage.end(), [](double x) { return std::isfinite(x); })) {
    ++isam_counters_.skipped_solves;
    stop();
    return;
  }
  // 3. Relinearise, reorder, refactorise and iterate to the batch MAP of the prefix.
  const IsamSolveOutcome outcome = IsamGaussNewton(&g, isam_, &isam_counters_).solve();
  if (outcome == IsamSolveOutcome::kFailed) stop();
  if (outcome != IsamSolveOutcome::kConverged) ++isam_counters_.unconverged_solves;
  ++isam_counters_.batch_steps;
  isam_counters_.batch_steps_at.push_back(step_);
  const double t1 = core::threadCpuSeconds();
  isam_counters_.batch_cpu_s += t1 - t0;
  if (stopped_) return;
  // 4. The state: the newest pose and the landmarks at the solution.
  for (int v : g.tail_vars) g.applyDelta(v);
  const double* x = g.newestPose();
  state_.setRobot(core::Pose2(x[0], x[1], x[2]));
  for (int s = 0; s < state_.landmarkCount(); ++s)
    state_.mean().segment<2>(SlamState::index(s)) =
        Eigen::Map<const Eigen::Vector2d>(g.value(g.landmark_var[s]));
  // 5. Their joint marginal, recovered from R's tail.
  recoverCovariance();
  isam_counters_.covariance_cpu_s += core::threadCpuSeconds() - t1;
  isam_counters_.max_nonzeros = std::max(isam_counters_.max_nonzeros, g.R.nonZeros());
}

std::vector<std::pair<std::string, double>> IsamLike::workCounters() const {
  const IsamLikeCounters& c = isam_counters_;
  return {{"batch_steps", c.batch_steps},
          {"fill_batch_steps", c.fill_batch_steps},
          {"gauss_newton_iterations", c.gauss_newton_iterations},
          {"chord_iterations", c.chord_iterations},
          {"backtracks", c.backtracks},
          {"floor_stops", c.floor_stops},
          {"cholesky_factorizations", c.cholesky_factorizations},
          {"ceres_fallbacks", c.ceres_fallbacks},
          {"unconverged_solves", c.unconverged_solves},
          {"covariance_failures", c.covariance_failures},
          {"givens_rows", static_cast<double>(c.givens_rows)},
          {"back_substitutions", static_cast<double>(c.back_substitutions)},
          {"max_tail", c.max_tail},
          {"max_nonzeros", static_cast<double>(c.max_nonzeros)},
          {"batch_cpu_s", c.batch_cpu_s},
          {"covariance_cpu_s", c.covariance_cpu_s}};
}

std::optional<estimators::CpuSplit> IsamLike::cpuSplit() const {
  estimators::CpuSplit split;
  split.batch_s = isam_counters_.batch_cpu_s;
  split.covariance_s = isam_counters_.covariance_cpu_s;
  return split;
}

Eigen::Matrix3d IsamLike::newestPoseMarginalFromFactor() const {
  const IsamGraph& g = *graph_;
  if (g.vars[g.pose_var.back()].col < 0) return Eigen::Matrix3d::Zero();  // pose 0 held
  // Its rows and the block's: the trailing part of R's elimination order.
  return recoverTrailingCovariance(g.R, g.vars[g.pose_var.back()].col).topLeftCorner<3, 3>();
}

void IsamLike::recoverCovariance() {
  // The joint marginal of [newest pose; landmarks]: exactly R's tail after a batch step.
  IsamGraph& g = *graph_;
  if (g.R.tailSize() == 0) return;
  std::vector<int> columns;
  const Eigen::MatrixXd S = recoverTrailingCovariance(g.R, g.R.tailStart(), &columns);
  if (!S.allFinite()) {
    ++isam_counters_.covariance_failures;
    return;
  }
  // State index of every tail column (by its id).
  std::vector<int> index_of(g.R.size(), -1);
  const int newest = g.pose_var.back();
  if (g.vars[newest].col >= 0)
    for (int c = 0; c < 3; ++c) index_of[g.vars[newest].col + c] = c;
  for (int s = 0; s < state_.landmarkCount(); ++s) {
    const int col = g.vars[g.landmark_var[s]].col;
    for (int c = 0; c < 2; ++c) index_of[col + c] = SlamState::index(s) + c;
  }
  std::vector<int> index(S.rows(), -1);
  for (int i = 0; i < S.rows(); ++i) index[i] = index_of[columns[i]];
  auto P = state_.cov();
  for (int i = 0; i < S.rows(); ++i)
    for (int j = 0; j < S.cols(); ++j)
      if (index[i] >= 0 && index[j] >= 0) P(index[i], index[j]) = S(i, j);
  state_.symmetrize();
}

}  // namespace ocslam::batch
