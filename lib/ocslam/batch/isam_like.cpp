#include "ocslam/batch/isam_like.h"

#include <time.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <limits>
#include <stdexcept>
#include <string>

#include "ocslam/batch/factors.h"
#include "ocslam/batch/map_continuation.h"
#include "ocslam/core/angles.h"
#include "ocslam/estimators/covariance_propagation.h"

namespace ocslam::batch {

using estimators::EstimatorOptions;
using estimators::ObservationOutcome;
using estimators::SlamState;

namespace {

double threadCpu() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

struct IsamLike::Graph {
  // Declared before the problem: the problem refers to it and is destroyed first.
  batch::PlanarPoseManifold manifold;
  std::unique_ptr<ceres::Problem> problem;
  // Every variable lives in one buffer allocated at reset: poses at 3 k, then landmarks at
  // landmark_base + 2 slot. Stable addresses, and their order does not depend on the heap:
  // ceres::Covariance orders parameter blocks by address, so scattered allocations would make
  // the marginals (and every later step) differ in the last bits from run to run.
  std::vector<double> storage;
  int max_poses = 0, max_landmarks = 0;
  int pose_count = 0, landmark_count = 0;
  double* pose(int k) { return storage.data() + 3 * k; }
  double* landmark(int slot) { return storage.data() + 3 * max_poses + 2 * slot; }
  double* newestPose() { return pose(pose_count - 1); }
  bool first_fixed = false;
  batch::MeasurementKind kind = batch::MeasurementKind::kRangeBearing;
  double stiff_sigma = 1e-6;
  bool any_degenerate = false;  ///< some odometry factor has a stiff (lateral) direction
  const std::map<int, core::KnownLandmark>* known_landmarks = nullptr;
};

IsamLike::IsamLike(EstimatorOptions options, IsamLikeOptions isam)
    : Estimator(options), isam_(isam) {
  if (isam_.resolve_every < 1) throw std::invalid_argument("isam-like: resolve_every < 1");
  if (!(isam_.lateral_sigma > 0.0)) throw std::invalid_argument("isam-like: lateral_sigma <= 0");
  if (!(isam_.lateral_sigma_step > 1.0))
    throw std::invalid_argument("isam-like: lateral_sigma_step must be > 1");
}

IsamLike::~IsamLike() = default;

void IsamLike::reset(const core::Recording& recording) {
  Estimator::reset(recording);
  isam_counters_ = IsamLikeCounters{};
  stopped_ = false;
  graph_ = std::make_unique<Graph>();
  Graph& g = *graph_;
  g.kind = batch::measurementKind(recording);  // throws for bearing-only and other models
  g.stiff_sigma = isam_.lateral_sigma;
  g.known_landmarks = &recording.known;
  ceres::Problem::Options po;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  g.problem = std::make_unique<ceres::Problem>(po);

  // A landmark is only ever created by an observation: their count bounds the landmarks.
  g.max_poses = static_cast<int>(std::max<std::size_t>(recording.steps.size(), 1));
  g.max_landmarks = static_cast<int>(recording.measurementCount());
  g.storage.assign(3 * static_cast<std::size_t>(g.max_poses) + 2 * g.max_landmarks, 0.0);
  g.pose_count = 1;
  double* x0 = g.pose(0);
  x0[0] = recording.start(0);
  x0[1] = recording.start(1);
  x0[2] = core::wrapAngle(recording.start(2));
  g.problem->AddParameterBlock(x0, 3, &g.manifold);
  // Gauge as the batch MAP's Gauge::kAuto: START's prior, or pose 0 held at START.
  g.first_fixed = batch::startIsTiny(recording, isam_.tiny_start_sigma);
  if (g.first_fixed) {
    g.problem->SetParameterBlockConstant(x0);
  } else {
    auto* prior = new ceres::AutoDiffCostFunction<batch::StartPrior, 3, 3>(new batch::StartPrior(
        recording.start, batch::sqrtInformation<3>(Eigen::Matrix3d(recording.start_cov), "START")));
    g.problem->AddResidualBlock(prior, nullptr, x0);
  }
  copyNewestPoseToState();
}

void IsamLike::copyNewestPoseToState() {
  const double* x = graph_->newestPose();
  state_.setRobot(core::Pose2(x[0], x[1], core::wrapAngle(x[2])));
}

void IsamLike::propagate(const ControlVec& o, const ControlCov& Q, double dt) {
  Graph& g = *graph_;
  const core::Pose2 x_prev = state_.robot();
  const core::Pose2 x_new = motion_->propagate(x_prev, o, dt);
  if (stopped_ || !x_new.allFinite()) {
    // The estimate is no longer finite: Ceres would abort the process on such a parameter
    // (docs/reliability.md). The smoother stops; its state stays non-finite, so the replay's
    // health check reports the run as failed.
    stopped_ = true;
    state_.setRobot(core::Pose2::Constant(std::numeric_limits<double>::quiet_NaN()));
    ++step_;
    ++counters_.propagations;
    return;
  }
  // The new pose starts at the motion model's prediction: the odometry residual is zero there.
  if (g.pose_count >= g.max_poses)
    throw std::logic_error("isam-like: more propagations than the recording has steps");
  double* xi = g.newestPose();
  double* xj = g.pose(g.pose_count++);
  xj[0] = x_new(0);
  xj[1] = x_new(1);
  xj[2] = x_new(2);
  g.problem->AddParameterBlock(xj, 3, &g.manifold);
  auto* factor =
      batch::makeOdometryFactor(*motion_, o, Q, dt, isam_.lateral_sigma, &g.stiff_sigma,
                                "isam-like: odometry covariance of step " + std::to_string(step_));
  g.any_degenerate = g.any_degenerate || factor->degenerate();
  g.problem->AddResidualBlock(
      new ceres::AutoDiffCostFunction<batch::OdometryFactor, 3, 3, 3>(factor), nullptr, xi, xj);
  ++step_;
  ++counters_.propagations;

  // Between re-solves the joint marginal of [newest pose; landmarks] is propagated as (32)-(33):
  // P_RR <- Phi_R P_RR Phi_R^T + G_R Q G_R^T, P_RL <- Phi_R P_RL (Std-EKF Jacobians).
  const Eigen::Matrix3d Phi = core::MotionModel::robotJacobian(x_prev.head<2>(), x_new.head<2>());
  const ControlJac G = motion_->noiseJacobian(x_prev(2), o, dt);
  auto P = state_.cov();
  const int n = state_.dim();
  const Eigen::Matrix3d P_RR =
      estimators::propagateRobotCovariance(Phi, P.topLeftCorner<3, 3>(), G, Q);
  if (n > 3) {
    const Eigen::MatrixXd P_RL = Phi * P.topRightCorner(3, n - 3);
    P.topRightCorner(3, n - 3) = P_RL;
    P.bottomLeftCorner(n - 3, 3) = P_RL.transpose();
  }
  P.topLeftCorner<3, 3>() = 0.5 * (P_RR + P_RR.transpose());
  state_.setRobot(x_new);

  if (step_ % isam_.resolve_every == 0) fullSolve();
}

ObservationOutcome IsamLike::observe(const core::Observation& obs) {
  if (stopped_ || obs.landmark_id < 0) return ObservationOutcome::kSkipped;
  if (obs.z.size() != 2 || obs.R.rows() != 2 || obs.R.cols() != 2)
    throw std::invalid_argument("isam-like: observation is not 2-D");
  Graph& g = *graph_;
  const core::Pose2 x_R = state_.robot();
  const Eigen::Matrix3d P_RR = state_.robotCov();
  const Eigen::Matrix2d R = obs.R;
  int slot = state_.slotOf(obs.landmark_id);
  const bool init = slot < 0;
  MeasJacRobot H_R;
  MeasJacLandmark H_L;
  Eigen::Vector2d p_L = init ? measurement_->inverse(x_R, obs.z) : state_.landmark(slot);
  measurement_->jacobians(x_R(2), p_L - x_R.head<2>(), &H_R, &H_L);
  const Eigen::Matrix<double, 2, 3> HR = H_R;
  const Eigen::Matrix2d HL = H_L;

  if (!init) {
    // The incremental step: one Gauss-Newton step on the newest pose and the landmarks against
    // the marginal prior, i.e. the update (21)-(24) with H at the current estimate.
    const int L = SlamState::index(slot);
    const int n = state_.dim();
    const auto P = state_.cov();
    if (PHt_buffer_.rows() < n) PHt_buffer_.resize(2 * n, kMaxMeasurementDim);
    PHt_buffer_.topRows(n).leftCols(2).noalias() =
        P.leftCols<3>() * HR.transpose() + P.middleCols<2>(L) * HL.transpose();
    const MeasCov S = HR * PHt_buffer_.topRows<3>().leftCols(2) +
                      HL * PHt_buffer_.middleRows<2>(L).leftCols(2) + R;
    const MeasVec nu = measurement_->difference(obs.z, measurement_->predict(x_R, p_L));
    if (!passesGate(S, nu)) return ObservationOutcome::kRejected;
    if (!kalmanUpdate(PHt_buffer_.topRows(n).leftCols(2), S, nu))
      throw std::runtime_error("isam-like: innovation covariance is not positive definite");
  } else {
    // New landmark: p_L = g(x_R, z) (42), the augmentation (49)-(51) with A_x = -H_L^-1 H_R,
    // P_LL = H_L^-1 (H_R P_RR H_R^T + R) H_L^-T. It is exactly determined by this measurement.
    const Eigen::Matrix2d Hinv = HL.inverse();
    const Eigen::Matrix2d P_LL = Hinv * (HR * P_RR * HR.transpose() + R) * Hinv.transpose();
    const Eigen::Matrix<double, 2, 3> A_x = -Hinv * HR;
    slot = state_.addLandmarkFromRobot(obs.landmark_id, p_L, A_x, 0.5 * (P_LL + P_LL.transpose()));
    if (g.landmark_count >= g.max_landmarks)
      throw std::logic_error("isam-like: more landmarks than the recording has observations");
    double* l = g.landmark(g.landmark_count++);
    l[0] = p_L(0);
    l[1] = p_L(1);
    g.problem->AddParameterBlock(l, 2);
    const auto it = g.known_landmarks->find(obs.landmark_id);
    if (it != g.known_landmarks->end()) {
      if (!(it->second.sigma > 0.0))
        throw std::invalid_argument("isam-like: KNOWN landmark " + std::to_string(obs.landmark_id) +
                                    " has a non-positive sigma");
      g.problem->AddResidualBlock(
          new ceres::AutoDiffCostFunction<batch::KnownLandmarkPrior, 2, 2>(
              new batch::KnownLandmarkPrior(it->second.p, it->second.sigma)),
          nullptr, l);
    }
  }

  const Eigen::Matrix2d W = batch::sqrtInformation<2>(R, "measurement");
  const Eigen::Vector2d z = obs.z;
  ceres::CostFunction* cost =
      g.kind == batch::MeasurementKind::kRangeBearing
          ? static_cast<ceres::CostFunction*>(
                new ceres::AutoDiffCostFunction<batch::RangeBearingFactor, 2, 3, 2>(
                    new batch::RangeBearingFactor(z, W)))
          : new ceres::AutoDiffCostFunction<batch::CartesianFactor, 2, 3, 2>(
                new batch::CartesianFactor(z, W));
  g.problem->AddResidualBlock(cost, nullptr, g.newestPose(), g.landmark(slot));
  copyStateToGraph();
  if (init) {
    ++counters_.initializations;
    return ObservationOutcome::kInitialized;
  }
  ++counters_.updates;
  return ObservationOutcome::kUpdated;
}

void IsamLike::copyStateToGraph() {
  // The incremental step moved the newest pose and the landmarks: the graph's values follow, so
  // the next re-solve starts from the current estimate (older poses keep theirs).
  Graph& g = *graph_;
  const core::Pose2 x = state_.robot();
  std::copy(x.data(), x.data() + 3, g.newestPose());
  for (int s = 0; s < state_.landmarkCount(); ++s) {
    const Eigen::Vector2d p = state_.landmark(s);
    std::copy(p.data(), p.data() + 2, g.landmark(s));
  }
}

void IsamLike::fullSolve() {
  Graph& g = *graph_;
  // A non-finite estimate (a run that has already diverged) must never reach Ceres, which
  // aborts the process on a non-finite parameter (docs/reliability.md). The state stays as it
  // is, so the replay's health check reports the run as failed, and no re-solve happens.
  if (stopped_ || !state_.mean().allFinite() || !state_.cov().allFinite()) {
    stopped_ = true;
    ++isam_counters_.skipped_solves;
    return;
  }
  const double t0 = threadCpu();
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  so.max_num_iterations = isam_.full_iterations;
  so.num_threads = 1;
  so.function_tolerance = 1e-12;
  so.gradient_tolerance = 1e-12;
  so.parameter_tolerance = 1e-12;
  so.logging_type = ceres::SILENT;
  // Continuation on the stiff lateral sigma, as the batch MAP (map_continuation.h): the
  // incremental steps move poses sideways, which a 1e-6 m lateral sigma makes a ~1e10 initial
  // cost; solving first with a soft sigma and tightening it by lateral_sigma_step reaches the
  // optimum quickly. Between re-solves the factors hold the final sigma again.
  const ceres::Solver::Summary summary =
      solveContinuation(so, g.problem.get(),
                        lateralSigmaSchedule(g.any_degenerate, isam_.lateral_sigma_start,
                                             isam_.lateral_sigma_step, isam_.lateral_sigma),
                        &g.stiff_sigma);
  g.stiff_sigma = isam_.lateral_sigma;
  if (summary.termination_type != ceres::CONVERGENCE) ++isam_counters_.unconverged_solves;
  const double t1 = threadCpu();
  ++isam_counters_.full_solves;
  isam_counters_.full_solve_steps.push_back(step_);
  isam_counters_.full_solve_cpu_s += t1 - t0;

  copyNewestPoseToState();
  const int landmarks = g.landmark_count;
  for (int s = 0; s < landmarks; ++s)
    state_.mean().segment<2>(SlamState::index(s)) =
        Eigen::Map<const Eigen::Vector2d>(g.landmark(s));

  // The joint marginal of [newest pose; every landmark] at the new optimum (ceres::Covariance,
  // SPARSE_QR of the whole Jacobian: every past pose marginalised). If Ceres cannot compute it
  // (rank-deficient problem) the propagated one is kept and the failure counted.
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::SPARSE_QR;
  co.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  co.num_threads = 1;
  ceres::Covariance covariance(co);
  std::vector<const double*> vars;  // in state order, with their tangent dimension
  std::vector<int> offset;
  const double* newest = g.newestPose();
  const bool newest_constant = g.pose_count == 1 && g.first_fixed;
  if (!newest_constant) {
    vars.push_back(newest);
    offset.push_back(0);
  }
  for (int s = 0; s < landmarks; ++s) {
    vars.push_back(g.landmark(s));
    offset.push_back(SlamState::index(s));
  }
  std::vector<std::pair<const double*, const double*>> blocks;
  for (std::size_t i = 0; i < vars.size(); ++i)
    for (std::size_t j = i; j < vars.size(); ++j) blocks.emplace_back(vars[i], vars[j]);
  if (!blocks.empty() && covariance.Compute(blocks, g.problem.get())) {
    auto P = state_.cov();
    P.setZero();
    Eigen::Matrix<double, 3, 3, Eigen::RowMajor> C;
    for (std::size_t i = 0; i < vars.size(); ++i)
      for (std::size_t j = i; j < vars.size(); ++j) {
        const int ri = offset[i] == 0 ? 3 : 2, rj = offset[j] == 0 ? 3 : 2;
        covariance.GetCovarianceBlockInTangentSpace(vars[i], vars[j], C.data());
        // Row-major ri x rj in the first ri * rj entries.
        for (int r = 0; r < ri; ++r)
          for (int c = 0; c < rj; ++c) {
            P(offset[i] + r, offset[j] + c) = C.data()[r * rj + c];
            P(offset[j] + c, offset[i] + r) = C.data()[r * rj + c];
          }
      }
    state_.symmetrize();
  } else {
    ++isam_counters_.covariance_failures;
  }
  isam_counters_.covariance_cpu_s += threadCpu() - t1;
}

}  // namespace ocslam::batch
