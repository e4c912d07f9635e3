#include "ocslam/batch/isam_like.h"

#include <ccolamd.h>
#include <time.h>

#include <Eigen/LU>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "ocslam/batch/covariance_recovery.h"
#include "ocslam/batch/factors.h"
#include "ocslam/batch/map_continuation.h"
#include "ocslam/batch/normal_equations.h"
#include "ocslam/batch/sparse_sqrt_information.h"
#include "ocslam/core/angles.h"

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

using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

}  // namespace

struct IsamLike::Graph {
  struct Var {
    int offset = 0;  ///< into storage and lin
    int dim = 0;     ///< 3 (pose) or 2 (landmark)
    int col = -1;    ///< first column of R; -1: held constant (pose 0 at START)
  };
  struct Factor {
    ceres::CostFunction* cost = nullptr;  ///< owned by the problem
    std::array<int, 2> vars{{-1, -1}};
    int nvars = 0;
    int rows = 0;
  };
  /// A factor's residual and whitened Jacobians (row-major rows x dim) at the current estimate.
  struct Linearization {
    std::array<double, 3> r{};
    std::array<std::array<double, 9>, 2> J{};
  };

  // Declared before the problem: the problem refers to it and is destroyed first.
  batch::PlanarPoseManifold manifold;
  std::unique_ptr<ceres::Problem> problem;  ///< the same factors, for the Ceres fallback
  // Every variable lives in one buffer allocated at reset (stable addresses for Ceres): poses
  // at 3 k, landmarks at landmark_base + 2 slot. `lin` holds the linearisation point of R.
  std::vector<double> storage, lin;
  int max_poses = 0, max_landmarks = 0;
  std::vector<Var> vars;
  std::vector<int> pose_var, landmark_var;  ///< var of pose k, of landmark slot s
  std::vector<Factor> factors;
  std::vector<int> tail_vars;  ///< variables whose columns are in R's tail
  SqrtInformation R;
  NormalEquations normal;  ///< the batch steps' J^T J and its Cholesky factor
  Eigen::VectorXd delta;   ///< per column of R: estimate = lin [+] delta
  bool first_fixed = false;
  batch::MeasurementKind kind = batch::MeasurementKind::kRangeBearing;
  double stiff_sigma = 1e-6;
  bool any_degenerate = false;  ///< some odometry factor has a stiff (lateral) direction
  const std::map<int, core::KnownLandmark>* known_landmarks = nullptr;

  double* value(int v) { return storage.data() + vars[v].offset; }
  double* newestPose() { return value(pose_var.back()); }
  bool isPose(int v) const { return vars[v].dim == 3; }

  int addVariable(const double* x, int dim, bool constant) {
    Var var;
    var.dim = dim;
    var.offset = dim == 3 ? 3 * static_cast<int>(pose_var.size())
                          : 3 * max_poses + 2 * static_cast<int>(landmark_var.size());
    if (dim == 3 && static_cast<int>(pose_var.size()) >= max_poses)
      throw std::logic_error("isam-like: more propagations than the recording has steps");
    if (dim == 2 && static_cast<int>(landmark_var.size()) >= max_landmarks)
      throw std::logic_error("isam-like: more landmarks than the recording has observations");
    const int v = static_cast<int>(vars.size());
    std::copy(x, x + dim, storage.data() + var.offset);
    std::copy(x, x + dim, lin.data() + var.offset);
    if (!constant) {
      // A pose enters as a new chain group (after the last pose, before the landmarks), a
      // landmark at the end of the block (batch/sparse_sqrt_information.h).
      var.col = R.addColumns(
          dim, dim == 3 ? SqrtInformation::Part::kChain : SqrtInformation::Part::kBlock);
      if (delta.size() < R.size()) {  // geometric growth, as R's own d
        Eigen::VectorXd grown =
            Eigen::VectorXd::Zero(std::max<Eigen::Index>(R.size(), 2 * delta.size()));
        grown.head(var.col) = delta.head(var.col);
        delta.swap(grown);
      }
      delta.segment(var.col, dim).setZero();
      tail_vars.push_back(v);
    }
    vars.push_back(var);
    (dim == 3 ? pose_var : landmark_var).push_back(v);
    if (dim == 3)
      problem->AddParameterBlock(value(v), 3, &manifold);
    else
      problem->AddParameterBlock(value(v), 2);
    if (constant) problem->SetParameterBlockConstant(value(v));
    return v;
  }

  /// Registers a factor on variables a (and b) with Ceres and in the factor list.
  int addFactor(ceres::CostFunction* cost, int a, int b = -1) {
    Factor f;
    f.cost = cost;
    f.vars = {{a, b}};
    f.nvars = b < 0 ? 1 : 2;
    f.rows = cost->num_residuals();
    if (b < 0)
      problem->AddResidualBlock(cost, nullptr, value(a));
    else
      problem->AddResidualBlock(cost, nullptr, value(a), value(b));
    factors.push_back(f);
    return static_cast<int>(factors.size()) - 1;
  }

  /// Residual and Jacobians of `cost` on (a, b) at the current estimate; false if not finite.
  bool linearize(const ceres::CostFunction* cost, int a, int b, Linearization* out) {
    const double* params[2] = {value(a), b < 0 ? nullptr : value(b)};
    double* jac[2] = {out->J[0].data(), out->J[1].data()};
    if (!cost->Evaluate(params, out->r.data(), jac)) return false;
    const int rows = cost->num_residuals();
    bool finite = true;
    for (int i = 0; i < rows; ++i) finite = finite && std::isfinite(out->r[i]);
    for (int k = 0; k < (b < 0 ? 1 : 2); ++k)
      for (int i = 0; i < rows * vars[k == 0 ? a : b].dim; ++i)
        finite = finite && std::isfinite(out->J[k][i]);
    return finite;
  }

  /// Every factor linearised at the current estimate, as the whitened system J delta = b
  /// (b = -r) over the columns of the current ordering: J's entries into `triplets` (cleared
  /// first), b into `b` (sized to the factors' rows); returns the cost 0.5 |r|^2 in `cost` and
  /// false if any residual or Jacobian is not finite. `l` is the caller's scratch.
  bool linearizeAll(std::vector<Eigen::Triplet<double>>* triplets, Eigen::VectorXd* b, double* cost,
                    Linearization* l) {
    triplets->clear();
    int row = 0;
    *cost = 0.0;
    bool finite = true;
    for (const auto& f : factors) {
      finite = linearize(f.cost, f.vars[0], f.nvars > 1 ? f.vars[1] : -1, l) && finite;
      for (int i = 0; i < f.rows; ++i) {
        (*b)(row + i) = -l->r[i];
        *cost += 0.5 * l->r[i] * l->r[i];
        for (int k = 0; k < f.nvars; ++k) {
          const Var& var = vars[f.vars[k]];
          if (var.col < 0) continue;
          for (int c = 0; c < var.dim; ++c)
            triplets->emplace_back(row + i, var.col + c, l->J[k][i * var.dim + c]);
        }
      }
      row += f.rows;
    }
    return finite;
  }

  /// Eliminates factor f's rows, linearised by `l` at the current estimate, into R:
  /// J (delta - delta_hat) = -r, i.e. J delta = -r + J delta_hat (delta_hat: current solution).
  void eliminate(const Factor& f, const Linearization& l) {
    int cols[6];
    double vals[6];
    for (int i = 0; i < f.rows; ++i) {
      int count = 0;
      double rhs = -l.r[i];
      for (int k = 0; k < f.nvars; ++k) {
        const Var& var = vars[f.vars[k]];
        if (var.col < 0) continue;
        for (int c = 0; c < var.dim; ++c) {
          const double Jv = l.J[k][i * var.dim + c];
          cols[count] = var.col + c;
          vals[count++] = Jv;
          rhs += Jv * delta(var.col + c);
        }
      }
      R.addRow(cols, vals, count, rhs);
    }
  }

  /// Variable v takes the estimate x (the state's, which the Kalman form of the same rows keeps
  /// equal to R's solution): storage = x, delta = x [-] lin, so that the next row is
  /// linearised at x and enters R relative to it.
  void setEstimate(int v, const double* x) {
    const Var& var = vars[v];
    double* value = storage.data() + var.offset;
    std::copy(x, x + var.dim, value);
    if (var.col < 0) return;
    const double* l = lin.data() + var.offset;
    for (int c = 0; c < var.dim; ++c) delta(var.col + c) = x[c] - l[c];
    if (var.dim == 3) delta(var.col + 2) = core::wrapAngle(delta(var.col + 2));
  }

  /// estimate of variable v = lin [+] delta (the pose manifold's Plus, heading wrapped).
  void applyDelta(int v) {
    const Var& var = vars[v];
    if (var.col < 0) return;
    const double* l = lin.data() + var.offset;
    double* x = storage.data() + var.offset;
    for (int c = 0; c < var.dim; ++c) x[c] = l[c] + delta(var.col + c);
    if (var.dim == 3) x[2] = core::wrapAngle(x[2]);
  }

  double cost() {
    double total = 0.0;
    Linearization l;
    for (const Factor& f : factors) {
      const double* params[2] = {value(f.vars[0]), f.nvars > 1 ? value(f.vars[1]) : nullptr};
      f.cost->Evaluate(params, l.r.data(), nullptr);
      for (int i = 0; i < f.rows; ++i) total += 0.5 * l.r[i] * l.r[i];
    }
    return total;
  }
};

IsamLike::IsamLike(EstimatorOptions options, IsamLikeOptions isam)
    : Estimator(options), isam_(isam) {
  if (isam_.batch_every < 1) throw std::invalid_argument("isam-like: batch_every < 1");
  if (isam_.max_period < 1) throw std::invalid_argument("isam-like: max_period < 1");
  if (isam_.gauss_newton_iterations < 1)
    throw std::invalid_argument("isam-like: gauss_newton_iterations < 1");
  if (!(isam_.step_tolerance > 0.0)) throw std::invalid_argument("isam-like: step_tolerance <= 0");
  if (!(isam_.accuracy >= 0.0)) throw std::invalid_argument("isam-like: accuracy < 0");
  if (!(isam_.lateral_sigma > 0.0)) throw std::invalid_argument("isam-like: lateral_sigma <= 0");
  if (!(isam_.lateral_sigma_step > 1.0))
    throw std::invalid_argument("isam-like: lateral_sigma_step must be > 1");
}

IsamLike::~IsamLike() = default;

void IsamLike::reset(const core::Recording& recording) {
  Estimator::reset(recording);
  isam_counters_ = IsamLikeCounters{};
  stopped_ = false;
  counted_steps_ = 0;
  informative_ = false;
  graph_ = std::make_unique<Graph>();
  Graph& g = *graph_;
  g.kind = batch::measurementKind(recording);  // throws for bearing-only and other models
  g.stiff_sigma = isam_.lateral_sigma;
  g.known_landmarks = isam_.use_known_priors ? &recording.known : &no_known_landmarks_;
  ceres::Problem::Options po;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  g.problem = std::make_unique<ceres::Problem>(po);

  // A landmark is only ever created by an observation: their count bounds the landmarks.
  g.max_poses = static_cast<int>(std::max<std::size_t>(recording.steps.size(), 1));
  g.max_landmarks = static_cast<int>(recording.measurementCount());
  g.storage.assign(3 * static_cast<std::size_t>(g.max_poses) + 2 * g.max_landmarks, 0.0);
  g.lin = g.storage;
  g.R.clear();
  g.delta.resize(0);
  const double x0[3] = {recording.start(0), recording.start(1),
                        core::wrapAngle(recording.start(2))};
  // Gauge as the batch MAP's Gauge::kAuto: START's prior, or pose 0 held at START.
  g.first_fixed = batch::startIsTiny(recording, isam_.tiny_start_sigma);
  const int v0 = g.addVariable(x0, 3, g.first_fixed);
  if (!g.first_fixed) {
    auto* prior = new ceres::AutoDiffCostFunction<batch::StartPrior, 3, 3>(new batch::StartPrior(
        recording.start, batch::sqrtInformation<3>(Eigen::Matrix3d(recording.start_cov), "START")));
    const int f = g.addFactor(prior, v0);
    Graph::Linearization l;
    g.linearize(prior, v0, -1, &l);
    g.eliminate(g.factors[f], l);
    ++isam_counters_.givens_rows;
  }
  state_.setRobot(core::Pose2(x0[0], x0[1], x0[2]));
}

void IsamLike::propagate(const ControlVec& o, const ControlCov& Q, double dt) {
  Graph& g = *graph_;
  const core::Pose2 x_prev = state_.robot();
  const core::Pose2 x_new = motion_->propagate(x_prev, o, dt);
  if (stopped_ || !x_new.allFinite()) {
    // The estimate is no longer finite: Ceres would abort the process on such a parameter
    // (docs/reliability.md), and R would only carry NaN. The smoother stops; its state stays
    // non-finite, so the replay's health check reports the run as failed.
    stopped_ = true;
    state_.setRobot(core::Pose2::Constant(std::numeric_limits<double>::quiet_NaN()));
    ++step_;
    ++counters_.propagations;
    return;
  }
  // The new pose enters at the end of the ordering, at the motion model's prediction, where
  // the odometry residual is zero: the solution of every older variable is unchanged.
  const int vi = g.pose_var.back();
  const double xp[3] = {x_prev(0), x_prev(1), x_prev(2)};
  g.setEstimate(vi, xp);
  const double xn[3] = {x_new(0), x_new(1), x_new(2)};
  const int vj = g.addVariable(xn, 3, false);
  auto* factor =
      batch::makeOdometryFactor(*motion_, o, Q, dt, isam_.lateral_sigma, &g.stiff_sigma,
                                "isam-like: odometry covariance of step " + std::to_string(step_));
  g.any_degenerate = g.any_degenerate || factor->degenerate();
  auto* cost = new ceres::AutoDiffCostFunction<batch::OdometryFactor, 3, 3, 3>(factor);
  const int f = g.addFactor(cost, vi, vj);
  Graph::Linearization l;
  if (!g.linearize(cost, vi, vj, &l)) {
    stopped_ = true;
    state_.setRobot(core::Pose2::Constant(std::numeric_limits<double>::quiet_NaN()));
    ++step_;
    ++counters_.propagations;
    return;
  }
  g.eliminate(g.factors[f], l);
  isam_counters_.givens_rows += 3;
  // The newest pose by back substitution of its rows, with the landmarks' solution, which the
  // odometry row does not change: the state's (the Kalman form of the same rows keeps them R's).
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

  // The joint marginal of [newest pose; landmarks] after the same row, the old pose
  // marginalised: with the whitened Jacobians A (old pose) and B (new pose) of the odometry
  // factor, Phi = -B^-1 A and the added noise B^-1 B^-T, i.e. (32)-(33).
  const Eigen::Map<const RowMat3> A(l.J[0].data()), B(l.J[1].data());
  const Eigen::Matrix3d Binv = B.inverse();
  const Eigen::Matrix3d Phi =
      g.vars[vi].col < 0 ? Eigen::Matrix3d::Zero() : Eigen::Matrix3d(-Binv * A);
  auto P = state_.cov();
  const int n = state_.dim();
  const Eigen::Matrix3d P_RR =
      Phi * P.topLeftCorner<3, 3>() * Phi.transpose() + Binv * Binv.transpose();
  if (n > 3) {
    const Eigen::MatrixXd P_RL = Phi * P.topRightCorner(3, n - 3);
    P.topRightCorner(3, n - 3) = P_RL;
    P.bottomLeftCorner(n - 3, 3) = P_RL.transpose();
  }
  P.topLeftCorner<3, 3>() = 0.5 * (P_RR + P_RR.transpose());
  const double* x = g.newestPose();
  state_.setRobot(core::Pose2(x[0], x[1], x[2]));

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
  Graph& g = *graph_;
  const core::Pose2 x_R = state_.robot();
  int slot = state_.slotOf(obs.landmark_id);
  const bool init = slot < 0;
  const Eigen::Matrix2d W = batch::sqrtInformation<2>(Eigen::Matrix2d(obs.R), "measurement");
  const Eigen::Vector2d z = obs.z;
  ceres::CostFunction* cost =
      g.kind == batch::MeasurementKind::kRangeBearing
          ? static_cast<ceres::CostFunction*>(
                new ceres::AutoDiffCostFunction<batch::RangeBearingFactor, 2, 3, 2>(
                    new batch::RangeBearingFactor(z, W)))
          : new ceres::AutoDiffCostFunction<batch::CartesianFactor, 2, 3, 2>(
                new batch::CartesianFactor(z, W));
  const int vr = g.pose_var.back();
  int vl = -1;
  if (init) {
    // New landmark: p_L = g(x_R, z) (42), at the end of the ordering.
    const Eigen::Vector2d p_L = measurement_->inverse(x_R, obs.z);
    const auto it = g.known_landmarks->find(obs.landmark_id);
    if (it != g.known_landmarks->end() && !(it->second.sigma > 0.0)) {
      delete cost;
      throw std::invalid_argument("isam-like: KNOWN landmark " + std::to_string(obs.landmark_id) +
                                  " has a non-positive sigma");
    }
    vl = g.addVariable(p_L.data(), 2, false);
  } else {
    vl = g.landmark_var[slot];
    const Eigen::Vector2d p_L = state_.landmark(slot);
    g.setEstimate(vl, p_L.data());
  }
  const double xr[3] = {x_R(0), x_R(1), x_R(2)};
  g.setEstimate(vr, xr);
  Graph::Linearization l;
  if (!g.linearize(cost, vr, vl, &l)) {
    delete cost;
    if (init) throw std::runtime_error("isam-like: a new landmark's measurement is not finite");
    return ObservationOutcome::kRejected;
  }
  const Eigen::Map<const Eigen::Matrix<double, 2, 3, Eigen::RowMajor>> HR(l.J[0].data());
  const Eigen::Map<const Eigen::Matrix2d> HL_col(l.J[1].data());
  const Eigen::Matrix2d HL = HL_col.transpose();  // the 2 x 2 block is stored row-major
  const MeasVec nu = -Eigen::Map<const Eigen::Vector2d>(l.r.data());

  if (!init) {
    // The marginal after the row: the update (21)-(24) with the whitened H = [H_R H_L] (unit
    // noise); the gate on the same whitened innovation.
    const int L = SlamState::index(slot);
    const int n = state_.dim();
    const auto P = state_.cov();
    if (PHt_buffer_.rows() < n) PHt_buffer_.resize(2 * n, kMaxMeasurementDim);
    PHt_buffer_.topRows(n).leftCols(2).noalias() =
        P.leftCols<3>() * HR.transpose() + P.middleCols<2>(L) * HL.transpose();
    const MeasCov S = HR * PHt_buffer_.topRows<3>().leftCols(2) +
                      HL * PHt_buffer_.middleRows<2>(L).leftCols(2) + Eigen::Matrix2d::Identity();
    if (!passesGate(S, nu)) {
      delete cost;
      return ObservationOutcome::kRejected;
    }
    if (!kalmanUpdate(PHt_buffer_.topRows(n).leftCols(2), S, nu))
      throw std::runtime_error("isam-like: innovation covariance is not positive definite");
  } else {
    // The augmentation (49)-(51) with A_x = -H_L^-1 H_R, P_LL = H_L^-1 (H_R P_RR H_R^T + I)
    // H_L^-T: the landmark is exactly determined by this row.
    const Eigen::Matrix2d Hinv = HL.inverse();
    const Eigen::Matrix2d P_LL =
        Hinv * (HR * state_.robotCov() * HR.transpose() + Eigen::Matrix2d::Identity()) *
        Hinv.transpose();
    const Eigen::Matrix<double, 2, 3> A_x = -Hinv * HR;
    const double* p = g.value(vl);
    slot = state_.addLandmarkFromRobot(obs.landmark_id, Eigen::Vector2d(p[0], p[1]), A_x,
                                       0.5 * (P_LL + P_LL.transpose()));
  }
  g.eliminate(g.factors[g.addFactor(cost, vr, vl)], l);
  isam_counters_.givens_rows += 2;
  informative_ = true;

  if (init) {
    const auto it = g.known_landmarks->find(obs.landmark_id);
    if (it != g.known_landmarks->end()) {
      auto* prior = new ceres::AutoDiffCostFunction<batch::KnownLandmarkPrior, 2, 2>(
          new batch::KnownLandmarkPrior(it->second.p, it->second.sigma));
      Graph::Linearization lp;
      if (!g.linearize(prior, vl, -1, &lp)) {
        delete prior;
        throw std::runtime_error("isam-like: a KNOWN prior is not finite");
      }
      // The prior's row on the landmark alone: H = W_known (2 x 2), unit noise.
      const Eigen::Map<const Eigen::Matrix<double, 2, 2, Eigen::RowMajor>> Hk(lp.J[0].data());
      const int L = SlamState::index(slot);
      const int n = state_.dim();
      const auto P = state_.cov();
      if (PHt_buffer_.rows() < n) PHt_buffer_.resize(2 * n, kMaxMeasurementDim);
      PHt_buffer_.topRows(n).leftCols(2).noalias() = P.middleCols<2>(L) * Hk.transpose();
      const MeasCov S = Hk * PHt_buffer_.middleRows<2>(L).leftCols(2) + Eigen::Matrix2d::Identity();
      const MeasVec nu_k = -Eigen::Map<const Eigen::Vector2d>(lp.r.data());
      if (!kalmanUpdate(PHt_buffer_.topRows(n).leftCols(2), S, nu_k))
        throw std::runtime_error("isam-like: KNOWN prior covariance is not positive definite");
      g.eliminate(g.factors[g.addFactor(prior, vl)], lp);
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
  Graph& g = *graph_;
  // A non-finite estimate (a run that has already diverged) must never reach Ceres, which
  // aborts the process on a non-finite parameter (docs/reliability.md). The state stays as it
  // is, so the replay's health check reports the run as failed, and no batch step happens.
  if (stopped_ || !state_.mean().allFinite() || !state_.cov().allFinite()) {
    stopped_ = true;
    ++isam_counters_.skipped_solves;
    return;
  }
  const double t0 = threadCpu();
  // Every variable at the current solution of R (the head's too), then relinearise.
  g.R.solveAll(&g.delta);
  for (std::size_t v = 0; v < g.vars.size(); ++v) g.applyDelta(static_cast<int>(v));
  if (!std::all_of(g.storage.begin(), g.storage.end(), [](double x) { return std::isfinite(x); })) {
    stopped_ = true;
    ++isam_counters_.skipped_solves;
    state_.setRobot(core::Pose2::Constant(std::numeric_limits<double>::quiet_NaN()));
    return;
  }
  if (!gaussNewton()) ++isam_counters_.unconverged_solves;
  ++isam_counters_.batch_steps;
  isam_counters_.batch_steps_at.push_back(step_);
  const double t1 = threadCpu();
  isam_counters_.batch_cpu_s += t1 - t0;
  if (stopped_) return;
  for (int v : g.tail_vars) g.applyDelta(v);
  const double* x = g.newestPose();
  state_.setRobot(core::Pose2(x[0], x[1], x[2]));
  for (int s = 0; s < state_.landmarkCount(); ++s)
    state_.mean().segment<2>(SlamState::index(s)) =
        Eigen::Map<const Eigen::Vector2d>(g.value(g.landmark_var[s]));
  recoverCovariance();
  isam_counters_.covariance_cpu_s += threadCpu() - t1;
  isam_counters_.max_nonzeros = std::max(isam_counters_.max_nonzeros, g.R.nonZeros());
}

bool IsamLike::gaussNewton() {
  Graph& g = *graph_;
  // The ordering (iSAM's: COLAMD on the variable blocks, the newest pose and the landmarks
  // last): CCOLAMD over the factor-by-variable block pattern with three constraint sets, the
  // older poses (0), the newest pose (1) and the landmarks (2), each ordered by fill within its
  // set. The newest pose is R's one chain group, the landmarks its block: the poses added until
  // the next batch step enter between them (batch/sparse_sqrt_information.h).
  std::vector<int> free_vars;
  std::vector<int> block_of(g.vars.size(), -1);
  for (std::size_t v = 0; v < g.vars.size(); ++v)
    if (g.vars[v].col >= 0) {
      block_of[v] = static_cast<int>(free_vars.size());
      free_vars.push_back(static_cast<int>(v));
    }
  const int nblocks = static_cast<int>(free_vars.size());
  const int nrows = static_cast<int>(g.factors.size());
  std::vector<int> count(nblocks + 1, 0);
  for (const auto& f : g.factors)
    for (int k = 0; k < f.nvars; ++k)
      if (block_of[f.vars[k]] >= 0) ++count[block_of[f.vars[k]] + 1];
  std::vector<int> p(nblocks + 1, 0);
  for (int c = 0; c < nblocks; ++c) p[c + 1] = p[c] + count[c + 1];
  const int nnz = p[nblocks];
  const std::size_t alen = ccolamd_recommended(nnz, nrows, nblocks);
  std::vector<int> A(std::max<std::size_t>(alen, 1), 0);
  {
    std::vector<int> fillp(p.begin(), p.end() - 1);
    for (int r = 0; r < nrows; ++r) {
      const auto& f = g.factors[r];
      for (int k = 0; k < f.nvars; ++k)
        if (block_of[f.vars[k]] >= 0) A[fillp[block_of[f.vars[k]]]++] = r;
    }
  }
  std::vector<int> cmember(nblocks);
  const int newest = g.pose_var.back();
  for (int c = 0; c < nblocks; ++c) {
    const int v = free_vars[c];
    cmember[c] = v == newest ? 1 : g.isPose(v) ? 0 : 2;
  }
  double knobs[CCOLAMD_KNOBS];
  int stats[CCOLAMD_STATS];
  ccolamd_set_defaults(knobs);
  std::vector<int> order(nblocks);
  if (nblocks > 0 && ccolamd(nrows, nblocks, static_cast<int>(A.size()), A.data(), p.data(), knobs,
                             stats, cmember.data())) {
    order.assign(p.begin(), p.begin() + nblocks);
  } else {
    for (int c = 0; c < nblocks; ++c) order[c] = c;
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return cmember[a] < cmember[b]; });
  }
  int col = 0, tail_start = 0;
  g.tail_vars.clear();
  for (int k = 0; k < nblocks; ++k) {
    const int v = free_vars[order[k]];
    if (cmember[order[k]] == 0) tail_start = col + g.vars[v].dim;
    if (cmember[order[k]] > 0) g.tail_vars.push_back(v);
    g.vars[v].col = col;
    col += g.vars[v].dim;
  }
  const int ncols = col;
  const int chain_columns = g.vars[newest].col >= 0 ? g.vars[newest].dim : 0;
  if (chain_columns > 0 && g.vars[newest].col != tail_start)
    throw std::logic_error("isam-like: the newest pose is not the first tail column");
  int rows = 0;
  for (const auto& f : g.factors) rows += f.rows;

  // The normal equations' pattern (once per ordering: the gradient J^T b of every iteration)
  // and, for the Cholesky, CHOLMOD's symbolic analysis, reused by every factorisation of this
  // batch step.
  bool cholesky = useCholesky();
  {
    std::vector<int> block_col, block_dim, block_at(g.vars.size(), -1);
    for (int k = 0; k < nblocks; ++k) {
      const int v = free_vars[order[k]];
      block_at[v] = k;
      block_col.push_back(g.vars[v].col);
      block_dim.push_back(g.vars[v].dim);
    }
    std::vector<std::pair<int, int>> factor_blocks(g.factors.size());
    for (std::size_t f = 0; f < g.factors.size(); ++f) {
      const auto& fa = g.factors[f];
      factor_blocks[f] = {block_at[fa.vars[0]], fa.nvars > 1 ? block_at[fa.vars[1]] : -1};
    }
    if (!g.normal.setPattern(block_col, block_dim, factor_blocks, cholesky)) cholesky = false;
  }

  const std::vector<double> before = g.storage;
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::VectorXd b(rows), step;
  Eigen::SparseMatrix<double> J(rows, ncols);
  Graph::Linearization l;
  // Every factor linearised at the current estimate: the gradient g = J^T b (b = -r) always;
  // with `factor`, also H = J^T J (Cholesky) or J itself (QR). Returns false if not finite.
  auto linearize = [&](double* cost, bool factor) {
    const bool qr = factor && !cholesky;
    g.normal.clear(!factor || qr);
    if (qr) triplets.clear();
    *cost = 0.0;
    bool finite = true;
    int row = 0;
    for (std::size_t f = 0; f < g.factors.size(); ++f) {
      const auto& fa = g.factors[f];
      finite = g.linearize(fa.cost, fa.vars[0], fa.nvars > 1 ? fa.vars[1] : -1, &l) && finite;
      double rhs[3];
      for (int i = 0; i < fa.rows; ++i) {
        rhs[i] = -l.r[i];
        *cost += 0.5 * l.r[i] * l.r[i];
      }
      g.normal.addFactor(static_cast<int>(f), fa.rows, l.J[0].data(), l.J[1].data(), rhs,
                         !factor || qr);
      if (qr) {
        for (int i = 0; i < fa.rows; ++i) {
          b(row + i) = rhs[i];
          for (int k = 0; k < fa.nvars; ++k) {
            const Graph::Var& var = g.vars[fa.vars[k]];
            if (var.col < 0) continue;
            for (int c = 0; c < var.dim; ++c)
              triplets.emplace_back(row + i, var.col + c, l.J[k][i * var.dim + c]);
          }
        }
        row += fa.rows;
      }
    }
    return finite;
  };
  // A Gauss-Newton step from a new factorisation at the current estimate (lin := estimate,
  // delta := step), Cholesky of H or QR of J. False if not finite or not factorisable.
  auto factorAndSolve = [&](double* cost) {
    std::copy(g.storage.begin(), g.storage.end(), g.lin.begin());
    if (!linearize(cost, true)) return false;
    if (cholesky) {
      ++isam_counters_.cholesky_factorizations;
      if (g.normal.factorize()) {
        g.normal.solve(&g.delta);
        return g.delta.allFinite();
      }
      // Not positive definite in floating point (a stiff direction squared past rounding):
      // this batch step continues with the QR of J.
      --isam_counters_.cholesky_factorizations;
      cholesky = false;
      if (!linearize(cost, true)) return false;
    }
    J.setFromTriplets(triplets.begin(), triplets.end());
    if (!g.R.factorize(J, b, tail_start, chain_columns)) return false;
    g.delta.setZero(ncols);
    g.R.solveAll(&g.delta);
    return g.delta.allFinite();
  };
  // The factor as R (lin its linearisation point), with d set so that R's solution is the
  // estimate lin [+] delta.
  auto keepFactor = [&]() {
    if (cholesky && keepQrFactor()) {
      // One QR of J at the last factorisation's point, lin (the same R^T R as the Cholesky's,
      // without its squared condition number): R's solution is still lin [+] delta.
      const std::vector<double> estimate = g.storage;
      std::copy(g.lin.begin(), g.lin.end(), g.storage.begin());
      cholesky = false;
      double unused = 0.0;
      const bool ok = linearize(&unused, true);
      g.storage = estimate;
      if (!ok) return false;
      J.setFromTriplets(triplets.begin(), triplets.end());
      if (!g.R.factorize(J, b, tail_start, chain_columns)) return false;
    } else if (cholesky && !g.normal.exportFactor(tail_start, chain_columns, &g.R)) {
      return false;
    }
    g.R.setSolution(g.delta);
    return true;
  };

  double previous_cost = std::numeric_limits<double>::infinity();
  double last_step = std::numeric_limits<double>::infinity();
  bool converged = false, factorized = false;
  int floor_count = 0;
  std::vector<double> prev_storage, step_storage;  // the estimate before and after the last step
  g.stiff_sigma = isam_.lateral_sigma;
  for (int it = 0; it < isam_.gauss_newton_iterations + 1; ++it) {
    // Relinearise every factor at the current estimate. While the steps are large, factorise
    // anew (Gauss-Newton); once the last step was at most relinearize_step, the factor of the
    // last linearisation serves for the step (a chord iteration: the new gradient, the last
    // factor), so the iteration still converges to J^T r = 0, the batch MAP of the prefix.
    double cost = 0.0;
    const bool chord = factorized && last_step <= isam_.relinearize_step;
    if (chord) {
      if (!linearize(&cost, false)) break;
      if (cholesky) {
        g.normal.solve(&step);
      } else {
        g.R.solveNormal(g.normal.gradient(), &step);
      }
      if (!step.allFinite()) break;
      ++isam_counters_.chord_iterations;
    } else {
      if (!factorAndSolve(&cost)) break;
      factorized = true;
    }
    // Diverging: the cost rose by more than rounding (1e-6 relative). The last step is then halved
    // until the cost falls (at most backtracking_halvings times; a step too long for the
    // linearisation, e.g. after a long drift), and the iteration restarts there with a new
    // factorisation.
    if (!(cost <= previous_cost * (1.0 + 1e-6))) {
      bool better = false;
      double alpha = 1.0;
      for (int h = 0; h < isam_.backtracking_halvings && !better; ++h) {
        alpha *= 0.5;
        for (std::size_t i = 0; i < g.storage.size(); ++i)
          g.storage[i] = prev_storage[i] + alpha * (step_storage[i] - prev_storage[i]);
        for (int v : g.pose_var) {
          double* x = g.value(v);
          const double* p0 = prev_storage.data() + g.vars[v].offset;
          const double* p1 = step_storage.data() + g.vars[v].offset;
          x[2] = core::wrapAngle(p0[2] + alpha * core::wrapAngle(p1[2] - p0[2]));
        }
        cost = g.cost();
        better = cost <= previous_cost * (1.0 + 1e-6);
      }
      if (!better) break;
      ++isam_counters_.backtracks;
      previous_cost = cost;
      last_step = std::numeric_limits<double>::infinity();
      continue;
    }
    // Stalled: the last step was small and the cost no longer falls, i.e. the iteration reached
    // its rounding floor (about 1e-9 m here, from the stiff lateral sigma): this linearisation
    // is the converged one.
    const bool stalled = last_step <= isam_.stall_step && cost >= previous_cost * (1.0 - 1e-14);
    const double cost_change = std::abs(previous_cost - cost);
    previous_cost = cost;
    ++isam_counters_.gauss_newton_iterations;
    // Gauss-Newton contracts linearly near the optimum: with rho = |step| / |previous step|
    // < 1, the estimate lies about rho / (1 - rho) |step| from the optimum (docs/estimators.md,
    // "Incremental smoothing (isam-like)"). Once that is below `accuracy` the iteration stops.
    const double step_norm =
        chord ? step.lpNorm<Eigen::Infinity>() : g.delta.lpNorm<Eigen::Infinity>();
    if (chord) g.delta += step;
    const double rho = step_norm / last_step;
    const bool accurate =
        std::isfinite(last_step) && rho < 1.0 && rho / (1.0 - rho) * step_norm <= isam_.accuracy;
    // At the noise floor: the steps no longer contract (rho >= 1/2) and the cost changes by at
    // most cost_floor relative, twice in a row. The solve's rounding (the stiff lateral sigma
    // over a long chain of poses) then dominates the step: further iterations only wander.
    floor_count = std::isfinite(last_step) && !(rho < 0.5) &&
                          cost_change <= isam_.cost_floor * std::max(cost, 1e-300)
                      ? floor_count + 1
                      : 0;
    const bool at_floor = floor_count >= 2;
    if (at_floor) ++isam_counters_.floor_stops;
    if (stalled || accurate || at_floor || step_norm <= isam_.step_tolerance) {
      converged = keepFactor();
      break;
    }
    last_step = step_norm;
    if (it == isam_.gauss_newton_iterations) break;
    prev_storage = g.storage;
    for (std::size_t v = 0; v < g.vars.size(); ++v) g.applyDelta(static_cast<int>(v));
    step_storage = g.storage;
  }
  if (converged) {
    for (std::size_t v = 0; v < g.vars.size(); ++v) g.applyDelta(static_cast<int>(v));
    return true;
  }
  // Gauss-Newton failed (the cost rose, or it ran out of iterations): Levenberg-Marquardt by
  // Ceres from the estimate before it, with the lateral-sigma continuation of the batch MAP.
  g.storage = before;
  ++isam_counters_.ceres_fallbacks;
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  so.max_num_iterations = isam_.full_iterations;
  so.num_threads = 1;
  so.function_tolerance = 1e-12;
  so.gradient_tolerance = 1e-12;
  so.parameter_tolerance = 1e-12;
  so.logging_type = ceres::SILENT;
  const ceres::Solver::Summary summary =
      solveContinuation(so, g.problem.get(),
                        lateralSigmaSchedule(g.any_degenerate, isam_.lateral_sigma_start,
                                             isam_.lateral_sigma_step, isam_.lateral_sigma),
                        &g.stiff_sigma);
  g.stiff_sigma = isam_.lateral_sigma;
  // R at Ceres' solution (one linearisation).
  double cost = 0.0;
  bool kept = factorAndSolve(&cost);
  if (kept) {
    g.delta.setZero(ncols);  // Ceres' optimum is the linearisation point
    kept = keepFactor();
  }
  if (!kept) {
    stopped_ = true;
    state_.setRobot(core::Pose2::Constant(std::numeric_limits<double>::quiet_NaN()));
    return false;
  }
  return summary.termination_type == ceres::CONVERGENCE;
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

bool IsamLike::useCholesky() const {
  switch (isam_.factorization) {
    case IsamFactorization::kQr:
      return false;
    case IsamFactorization::kCholesky:
    case IsamFactorization::kCholeskyThenQr:
      // Even with the stiff lateral sigma (docs/estimators.md): the estimate still converges
      // to the batch MAP; the factor's rounding (eps cond(J)^2) reaches the marginals unless
      // the kept factor is a QR (kCholeskyThenQr).
      return true;
    case IsamFactorization::kAuto:
    default:
      // The stiff lateral sigma (1e-6 m) makes J^T J's condition number ~1e20: QR of J then.
      // With no stiff direction J^T J is well conditioned and its Cholesky much cheaper.
      return !graph_->any_degenerate;
  }
}

bool IsamLike::keepQrFactor() const {
  return isam_.factorization == IsamFactorization::kCholeskyThenQr && graph_->any_degenerate;
}

Eigen::Matrix3d IsamLike::newestPoseMarginalFromFactor() const {
  const Graph& g = *graph_;
  if (g.vars[g.pose_var.back()].col < 0) return Eigen::Matrix3d::Zero();  // pose 0 held
  // Its rows and the block's: the trailing part of R's elimination order.
  return recoverTrailingCovariance(g.R, g.vars[g.pose_var.back()].col).topLeftCorner<3, 3>();
}

Eigen::MatrixXd IsamLike::tailMarginalFromFactor() const {
  return recoverTrailingCovariance(graph_->R, graph_->R.tailStart());
}

void IsamLike::recoverCovariance() {
  // The joint marginal of [newest pose; landmarks]: exactly R's tail after a batch step.
  Graph& g = *graph_;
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
