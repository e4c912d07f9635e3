#include "ocslam/batch/map_problem.h"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <utility>

#include "ocslam/batch/factors.h"
#include "ocslam/batch/map_continuation.h"
#include "ocslam/core/angles.h"
#include "ocslam/models/range_bearing_model.h"

namespace ocslam::batch {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

class ProgressCallback final : public ceres::IterationCallback {
 public:
  explicit ProgressCallback(const std::function<void(const IterationInfo&)>& f) : f_(f) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    IterationInfo info;
    info.iteration = s.iteration;
    info.cost = s.cost;
    info.cost_change = s.cost_change;
    info.gradient_max_norm = s.gradient_max_norm;
    info.step_successful = s.step_is_successful;
    info.cumulative_time_s = s.cumulative_time_in_seconds;
    info.stage = stage_;
    info.lateral_sigma = lateral_sigma_;
    f_(info);
    return ceres::SOLVER_CONTINUE;
  }
  void setStage(int stage, double lateral_sigma) {
    stage_ = stage;
    lateral_sigma_ = lateral_sigma;
  }

 private:
  int stage_ = 0;
  double lateral_sigma_ = 0.0;
  const std::function<void(const IterationInfo&)>& f_;
};

/// Throws std::invalid_argument unless `guess` has one usable pose per step of `rec`.
void checkGuess(const core::Recording& rec, const MapInitialGuess& guess) {
  const std::size_t n = rec.steps.size();
  if (guess.poses.size() != n)
    throw std::invalid_argument("batch MAP: the initial guess has " +
                                std::to_string(guess.poses.size()) + " poses for " +
                                std::to_string(n) + " steps");
  if (const std::string problem = initialGuessProblem(guess); !problem.empty())
    throw std::invalid_argument("batch MAP: unusable initial guess: " + problem);
}

/// The variables of the problem: poses in one array of 3n (stable addresses), landmarks in a map
/// (stable nodes).
struct MapVariables {
  std::vector<double> poses;
  std::map<int, Eigen::Vector2d> landmarks;
  double* pose(std::size_t k) { return &poses[3 * k]; }
  std::size_t poseCount() const { return poses.size() / 3; }
};

/// The poses from the guess (heading wrapped), every observed landmark from the guess or, failing
/// that, from its first sighting at the guess pose.
MapVariables initialVariables(const core::Recording& rec, const MapInitialGuess& guess) {
  const std::size_t n = rec.steps.size();
  MapVariables vars;
  vars.poses.resize(3 * n);
  for (std::size_t k = 0; k < n; ++k) {
    Eigen::Map<Eigen::Vector3d> x(vars.pose(k));
    x = guess.poses[k];
    vars.poses[3 * k + 2] = core::wrapAngle(vars.poses[3 * k + 2]);
  }
  for (std::size_t k = 0; k < n; ++k)
    for (const core::Observation& obs : rec.steps[k].observations) {
      if (obs.landmark_id < 0 || vars.landmarks.count(obs.landmark_id)) continue;
      const auto it = guess.landmarks.find(obs.landmark_id);
      vars.landmarks[obs.landmark_id] = it != guess.landmarks.end()
                                            ? it->second
                                            : rec.measurement->inverse(guess.poses[k], obs.z);
    }
  return vars;
}

/// Every pose (on `pose_manifold`), then every landmark, as parameter blocks of `problem`.
void addVariables(MapVariables* vars, ceres::Manifold* pose_manifold, ceres::Problem* problem) {
  for (std::size_t k = 0; k < vars->poseCount(); ++k)
    problem->AddParameterBlock(vars->pose(k), 3, pose_manifold);
  for (auto& [id, p] : vars->landmarks) problem->AddParameterBlock(p.data(), 2);
}

/// The gauge. The graph is invariant to a rigid motion of everything; START's prior fixes it, or,
/// when that prior is tiny (the Victoria Park graph's 1e-5) or absent, pose 0 is held constant at
/// START, which fixes the same gauge without a near-singular prior. True when pose 0 is held.
bool fixGauge(const core::Recording& rec, const MapOptions& options, MapVariables* vars,
              ceres::Problem* problem) {
  const bool fix_first =
      options.gauge == Gauge::kFixFirstPose ||
      (options.gauge == Gauge::kAuto && startIsTiny(rec, options.tiny_start_sigma));
  if (fix_first) {
    Eigen::Map<Eigen::Vector3d> x0(vars->pose(0));
    x0 = rec.start;
    x0(2) = core::wrapAngle(x0(2));
    problem->SetParameterBlockConstant(vars->pose(0));
  } else {
    problem->AddResidualBlock(new ceres::AutoDiffCostFunction<StartPrior, 3, 3>(new StartPrior(
                                  rec.start, sqrtInformation<3>(rec.start_cov, "START"))),
                              nullptr, vars->pose(0));
  }
  return fix_first;
}

/// Odometry: step k's control moves pose k to pose k + 1; the last step's is never applied. The
/// factors read the stage's stiff sigma from *stiff_sigma. True when any factor has a degenerate
/// direction (then the solve needs the continuation).
bool addOdometryFactors(const core::Recording& rec, const MapOptions& options,
                        const double* stiff_sigma, MapVariables* vars, ceres::Problem* problem,
                        MapSummary* summary) {
  bool any_degenerate = false;
  for (std::size_t k = 0; k + 1 < rec.steps.size(); ++k) {
    const core::Step& s = rec.steps[k];
    const double dt = rec.steps[k + 1].t - s.t;
    auto* factor =
        makeOdometryFactor(*rec.motion, s.control, s.Q, dt, options.lateral_sigma, stiff_sigma,
                           "batch MAP: odometry covariance of step " + std::to_string(k));
    any_degenerate = any_degenerate || factor->degenerate();
    problem->AddResidualBlock(new ceres::AutoDiffCostFunction<OdometryFactor, 3, 3, 3>(factor),
                              nullptr, vars->pose(k), vars->pose(k + 1));
    ++summary->odometry_factors;
  }
  return any_degenerate;
}

/// One factor per observation with a known correspondence (`loss` may be null).
void addMeasurementFactors(const core::Recording& rec, MeasurementKind kind,
                           ceres::LossFunction* loss, MapVariables* vars, ceres::Problem* problem,
                           MapSummary* summary) {
  for (std::size_t k = 0; k < rec.steps.size(); ++k)
    for (const core::Observation& obs : rec.steps[k].observations) {
      if (obs.landmark_id < 0) {
        ++summary->observations_without_id;
        continue;
      }
      if (obs.z.size() != 2 || obs.R.rows() != 2 || obs.R.cols() != 2)
        throw std::invalid_argument("batch MAP: observation is not 2-D");
      const Eigen::Vector2d z = obs.z;
      const Eigen::Matrix2d W = sqrtInformation<2>(Eigen::Matrix2d(obs.R), "measurement");
      ceres::CostFunction* cost =
          kind == MeasurementKind::kRangeBearing
              ? static_cast<ceres::CostFunction*>(
                    new ceres::AutoDiffCostFunction<RangeBearingFactor, 2, 3, 2>(
                        new RangeBearingFactor(z, W)))
              : new ceres::AutoDiffCostFunction<CartesianFactor, 2, 3, 2>(
                    new CartesianFactor(z, W));
      problem->AddResidualBlock(cost, loss, vars->pose(k),
                                vars->landmarks.at(obs.landmark_id).data());
      ++summary->measurement_factors;
    }
}

/// A prior for every observed KNOWN landmark.
void addKnownPriors(const core::Recording& rec, MapVariables* vars, ceres::Problem* problem,
                    MapSummary* summary) {
  for (auto& [id, p] : vars->landmarks) {
    const auto it = rec.known.find(id);
    if (it == rec.known.end()) continue;
    if (!(it->second.sigma > 0.0))
      throw std::invalid_argument("batch MAP: KNOWN landmark " + std::to_string(id) +
                                  " has a non-positive sigma");
    problem->AddResidualBlock(new ceres::AutoDiffCostFunction<KnownLandmarkPrior, 2, 2>(
                                  new KnownLandmarkPrior(it->second.p, it->second.sigma)),
                              nullptr, p.data());
    ++summary->known_priors;
  }
}

/// Levenberg-Marquardt with the chosen sparse solver (`progress` may be null). Throws
/// std::runtime_error if Ceres rejects the options.
ceres::Solver::Options solverOptions(const MapOptions& options, MapVariables* vars,
                                     ceres::IterationCallback* progress) {
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  so.max_num_iterations = options.max_iterations;
  so.num_threads = options.num_threads;
  so.function_tolerance = options.function_tolerance;
  so.gradient_tolerance = options.gradient_tolerance;
  so.parameter_tolerance = options.parameter_tolerance;
  so.minimizer_progress_to_stdout = false;
  so.logging_type = ceres::SILENT;
  if (options.solver == LinearSolver::kSparseSchur) {
    // Landmarks only touch poses, so they form an independent set: eliminate them first.
    so.linear_solver_type = ceres::SPARSE_SCHUR;
    auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
    for (auto& [id, p] : vars->landmarks) ordering->AddElementToGroup(p.data(), 0);
    for (std::size_t k = 0; k < vars->poseCount(); ++k)
      ordering->AddElementToGroup(vars->pose(k), 1);
    so.linear_solver_ordering = ordering;
  } else {
    so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  }
  if (progress) so.callbacks.push_back(progress);
  std::string why;
  if (!so.IsValid(&why)) throw std::runtime_error("batch MAP: invalid Ceres options: " + why);
  return so;
}

/// The solve, in continuation stages on the stiff sigma (map_continuation.h). Started from a
/// filter's poses, which move sideways, a 1e-6 m lateral sigma makes the initial cost ~1e10 and
/// Levenberg-Marquardt crawls along the curved constraint (a few mrad of heading per step;
/// hundreds of iterations); from a soft sigma tightened by lateral_sigma_step per stage it
/// reaches the same optimum in a few iterations per stage. Models without a degenerate direction
/// (relative-pose odometry) need one stage only. Fills the solve's part of `summary`.
void solveStages(const MapOptions& options, bool any_degenerate, const ceres::Solver::Options& so,
                 ProgressCallback* progress, double* stiff_sigma, ceres::Problem* problem,
                 MapSummary* summary) {
  const std::vector<double> schedule =
      lateralSigmaSchedule(any_degenerate, options.lateral_sigma_start, options.lateral_sigma_step,
                           options.lateral_sigma);
  // The initial cost is that of the final (stiffest) problem at the initial guess.
  problem->Evaluate(ceres::Problem::EvaluateOptions(), &summary->initial_cost, nullptr, nullptr,
                    nullptr);
  ContinuationHooks hooks;
  if (progress)
    hooks.before_stage = [progress](std::size_t stage, double sigma) {
      progress->setStage(static_cast<int>(stage), sigma);
    };
  hooks.after_stage = [summary](std::size_t, double sigma, const ceres::Solver::Summary& cs) {
    summary->stages.push_back({sigma, cs.num_successful_steps + cs.num_unsuccessful_steps,
                               cs.initial_cost, cs.final_cost, cs.total_time_in_seconds,
                               cs.BriefReport()});
    summary->iterations += summary->stages.back().iterations;
    summary->solver_time_s += cs.total_time_in_seconds;
  };
  const ceres::Solver::Summary cs = solveContinuation(so, problem, schedule, stiff_sigma, hooks);
  summary->brief_report = cs.BriefReport();
  summary->full_report = cs.FullReport();
  summary->usable = cs.IsSolutionUsable();
  summary->converged = cs.termination_type == ceres::CONVERGENCE;
  summary->final_cost = cs.final_cost;
  summary->residuals = cs.num_residuals_reduced;
  summary->free_variables = cs.num_effective_parameters_reduced;
}

/// The solution's poses (heading wrapped) and landmarks.
void extractSolution(const core::Recording& rec, const MapVariables& vars, MapResult* result) {
  const std::size_t n = rec.steps.size();
  result->poses.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    result->poses[k].t = rec.steps[k].t;
    result->poses[k].x = Eigen::Map<const Eigen::Vector3d>(&vars.poses[3 * k]);
    result->poses[k].x(2) = core::wrapAngle(result->poses[k].x(2));
  }
  result->landmarks = vars.landmarks;
}

/// Marginals of every variable's own block. ceres::Covariance returns row-major blocks that are
/// symmetric only to rounding: read them row-major and symmetrise (the reference file stores the
/// upper triangle). A constant pose (pose 0 when `first_fixed`) has zero covariance.
void computeMarginals(const MapOptions& options, bool first_fixed, MapVariables* vars,
                      ceres::Problem* problem, MapResult* result) {
  const Clock::time_point tc = Clock::now();
  const std::size_t n = vars->poseCount();
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::SPARSE_QR;
  co.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  co.num_threads = options.num_threads;
  co.apply_loss_function = true;
  ceres::Covariance covariance(co);
  std::vector<std::pair<const double*, const double*>> blocks;
  for (std::size_t k = first_fixed ? 1 : 0; k < n; ++k)
    blocks.emplace_back(vars->pose(k), vars->pose(k));
  for (const auto& [id, p] : vars->landmarks) blocks.emplace_back(p.data(), p.data());
  if (!covariance.Compute(blocks, problem))
    throw std::runtime_error("batch MAP: ceres::Covariance failed (rank-deficient problem?)");
  using RowMajor3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
  using RowMajor2 = Eigen::Matrix<double, 2, 2, Eigen::RowMajor>;
  result->pose_covariances.assign(n, Eigen::Matrix3d::Zero());
  for (std::size_t k = first_fixed ? 1 : 0; k < n; ++k) {
    RowMajor3 C;
    covariance.GetCovarianceBlockInTangentSpace(vars->pose(k), vars->pose(k), C.data());
    result->pose_covariances[k] = 0.5 * (C + C.transpose());
  }
  for (const auto& [id, p] : vars->landmarks) {
    RowMajor2 C;
    covariance.GetCovarianceBlock(p.data(), p.data(), C.data());
    result->landmark_covariances[id] = 0.5 * (C + C.transpose());
  }
  result->has_covariance = true;
  result->summary.covariance_time_s = secondsSince(tc);
}

}  // namespace

void validateMapProblem(const core::Recording& rec, const MapOptions& o) {
  if (rec.steps.empty()) throw std::invalid_argument("batch MAP: the recording has no steps");
  if (!rec.motion || !rec.measurement)
    throw std::invalid_argument("batch MAP: the recording has no motion or measurement model");
  if (o.max_iterations < 0) throw std::invalid_argument("batch MAP: max_iterations < 0");
  if (o.num_threads < 1) throw std::invalid_argument("batch MAP: num_threads < 1");
  if (o.robust_loss && !(o.robust_scale > 0.0))
    throw std::invalid_argument("batch MAP: robust_scale must be positive");
  if (!(o.lateral_sigma > 0.0)) throw std::invalid_argument("batch MAP: lateral_sigma <= 0");
  if (!(o.lateral_sigma_step > 1.0))
    throw std::invalid_argument("batch MAP: lateral_sigma_step must be > 1");
}

const char* linearSolverName(LinearSolver solver) {
  return solver == LinearSolver::kSparseSchur ? "sparse-schur" : "sparse-normal-cholesky";
}

std::optional<LinearSolver> linearSolverFromName(std::string_view name) {
  if (name == "sparse-normal-cholesky") return LinearSolver::kSparseNormalCholesky;
  if (name == "sparse-schur") return LinearSolver::kSparseSchur;
  return std::nullopt;
}

double MapSummary::normalizedChi2() const {
  const int dof = residuals - free_variables;
  return dof > 0 ? 2.0 * final_cost / dof : std::numeric_limits<double>::quiet_NaN();
}

core::Recording firstSteps(const core::Recording& recording, int max_poses) {
  core::Recording out = recording;
  if (max_poses >= 0 && static_cast<std::size_t>(max_poses) < out.steps.size()) {
    const bool truth = out.hasTruth();
    out.steps.resize(max_poses);
    if (truth) out.truth.resize(max_poses);
  }
  return out;
}

std::string initialGuessProblem(const MapInitialGuess& guess) {
  if (!guess.problem.empty()) return guess.problem;
  for (std::size_t k = 0; k < guess.poses.size(); ++k)
    if (!guess.poses[k].allFinite()) return "pose " + std::to_string(k) + " is not finite";
  for (const auto& [id, p] : guess.landmarks)
    if (!p.allFinite()) return "landmark " + std::to_string(id) + " is not finite";
  return {};
}

MapInitialGuess deadReckoningGuess(const core::Recording& recording) {
  MapInitialGuess guess;
  guess.poses.reserve(recording.steps.size());
  core::Pose2 x = recording.start;
  for (std::size_t k = 0; k < recording.steps.size(); ++k) {
    if (k > 0) {
      const core::Step& prev = recording.steps[k - 1];
      x = recording.motion->propagate(x, prev.control, recording.steps[k].t - prev.t);
    }
    guess.poses.push_back(x);
  }
  return guess;
}

MapResult solveMap(const core::Recording& rec, const MapInitialGuess& guess,
                   const MapOptions& options) {
  validateMapProblem(rec, options);
  const MeasurementKind kind = measurementKind(rec);
  checkGuess(rec, guess);

  MapResult result;
  result.source = rec.source;
  MapSummary& summary = result.summary;
  summary.solver = linearSolverName(options.solver);
  summary.init = "given";
  MapVariables vars = initialVariables(rec, guess);

  // The manifold and the loss (if any) are shared by many blocks and outlive the problem.
  PlanarPoseManifold pose_manifold;
  std::unique_ptr<ceres::LossFunction> loss;
  if (options.robust_loss) loss = std::make_unique<ceres::HuberLoss>(options.robust_scale);
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  addVariables(&vars, &pose_manifold, &problem);
  summary.first_pose_fixed = fixGauge(rec, options, &vars, &problem);
  double stiff_sigma = options.lateral_sigma;  // the current stage's (solveStages sets it)
  const bool any_degenerate =
      addOdometryFactors(rec, options, &stiff_sigma, &vars, &problem, &summary);
  addMeasurementFactors(rec, kind, loss.get(), &vars, &problem, &summary);
  addKnownPriors(rec, &vars, &problem, &summary);

  std::unique_ptr<ProgressCallback> progress;
  if (options.on_iteration) progress = std::make_unique<ProgressCallback>(options.on_iteration);
  const ceres::Solver::Options so = solverOptions(options, &vars, progress.get());
  solveStages(options, any_degenerate, so, progress.get(), &stiff_sigma, &problem, &summary);

  extractSolution(rec, vars, &result);
  if (options.compute_covariance && summary.usable)
    computeMarginals(options, summary.first_pose_fixed, &vars, &problem, &result);
  return result;
}

}  // namespace ocslam::batch
