#pragma once
// Batch MAP estimation over a whole Recording with known correspondences: every pose of the
// trajectory and every observed landmark are the variables of one non-linear least-squares
// problem solved by Ceres (Levenberg-Marquardt), which makes a reference for the filters the way
// the paper's Section VIII-A uses its batch MAP. Factors (docs/map.md, "Factors"):
//
//   odometry     one per propagation k -> k+1, from the recording's own motion model and noise:
//                e = [C(phi_k)^T (p_k+1 - p_k) - d(o_k); wrap(phi_k+1 - phi_k - dphi(o_k))],
//                whitened in the eigenbasis of its covariance D Q D^T, D = d[d; dphi]/do
//                (motion_model.h). D Q D^T is rank 2 for the unicycle and the Ackermann car (no
//                lateral motion): a direction no control noise reaches gets a stiff sigma
//                (lateral_sigma, 1e-6 m), approached by continuation from a soft one. The
//                relative-pose model's full-rank Q gives the plain whitened residual.
//   measurement  one per observation with landmark_id >= 0, whitened by its R:
//                range-bearing (bearing wrapped) or Cartesian, r = C(phi)^T (p_L - p_R).
//   known        (p_L - p_known) / sigma for every observed KNOWN landmark.
//   gauge        the START prior, or the first pose held constant at START (see Gauge).
//
// The public interface is Ceres-free (Ceres is a private dependency of the library).

#include <Eigen/Core>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "ocslam/core/pose2.h"
#include "ocslam/core/recording.h"

namespace ocslam::batch {

/// The sparse linear solver of the Levenberg-Marquardt steps (SuiteSparse CHOLMOD both).
enum class LinearSolver {
  kSparseNormalCholesky,  ///< Cholesky of J^T J (the default)
  kSparseSchur,           ///< landmarks eliminated first (ordering group 0), then poses
};
/// "sparse-normal-cholesky", "sparse-schur" (the CLI spelling).
const char* linearSolverName(LinearSolver solver);
std::optional<LinearSolver> linearSolverFromName(std::string_view name);

/// Where the initial guess comes from.
enum class Initialization {
  kFilter,         ///< a filter run (MapOptions::init_estimator): per-step poses, final map
  kDeadReckoning,  ///< the motion model integrated from START
};

/// How the gauge (global position and heading) is fixed.
enum class Gauge {
  /// kFixFirstPose if START's covariance is tiny (largest sigma below tiny_start_sigma) or not
  /// positive definite, else kStartPrior.
  kAuto,
  kStartPrior,    ///< a whitened prior on pose 0 from START and its covariance
  kFixFirstPose,  ///< pose 0 held constant at START (no prior residual)
};

/// One Levenberg-Marquardt iteration, for progress messages.
struct IterationInfo {
  int iteration = 0;
  double cost = 0.0;
  double cost_change = 0.0;
  double gradient_max_norm = 0.0;
  bool step_successful = false;
  double cumulative_time_s = 0.0;  ///< within the stage
  int stage = 0;                   ///< continuation stage (see MapOptions::lateral_sigma_start)
  double lateral_sigma = 0.0;      ///< the stage's stiff sigma
};

struct MapOptions {
  LinearSolver solver = LinearSolver::kSparseNormalCholesky;
  int max_iterations = 200;
  int num_threads = 1;
  /// Huber loss on the measurement factors (whitened units: scale 1 = one sigma); off by default.
  bool robust_loss = false;
  double robust_scale = 1.0;

  Initialization init = Initialization::kFilter;
  std::string init_estimator = "oc-ekf";  ///< any registry::makeEstimator name
  /// Tried in order when the init_estimator's run is unusable (its state failed the health
  /// checks, or a pose or landmark is not finite): estimator names or "dead-reckoning". Empty:
  /// no fallback, solveMap throws InitialGuessError instead. Each rejected guess is noted in
  /// MapSummary::init_rejected.
  std::vector<std::string> init_fallbacks = {"oc-ukf", "dead-reckoning"};

  Gauge gauge = Gauge::kAuto;
  double tiny_start_sigma = 1e-4;  ///< m and rad, for Gauge::kAuto
  /// Floor of the odometry increment covariance's eigenvalues (m, rad): the stiff sigma of the
  /// direction a rank-2 motion model cannot move (docs/map.md: 1e-6 m changes the solution by
  /// less than 1e-6 m; far stiffer fails to converge).
  double lateral_sigma = 1e-6;
  /// Continuation for models with such a direction: solve with stiff sigma lateral_sigma_start,
  /// then divide it by lateral_sigma_step per stage down to lateral_sigma (a stage at or below
  /// lateral_sigma is the last). max_iterations applies to each stage.
  double lateral_sigma_start = 1e-2;
  double lateral_sigma_step = 100.0;

  /// Use only the first max_poses steps of the recording (-1: all).
  int max_poses = -1;
  /// Marginal covariances of every pose and landmark (ceres::Covariance, SPARSE_QR).
  bool compute_covariance = false;

  // Convergence (Ceres' Solver::Options of the same names). Tighter than Ceres' defaults so that
  // both linear solvers land on the same optimum to well below 1e-6.
  double function_tolerance = 1e-12;
  double gradient_tolerance = 1e-12;
  double parameter_tolerance = 1e-12;

  /// Called after every iteration (may be empty).
  std::function<void(const IterationInfo&)> on_iteration;
};

/// The initial values of the variables.
struct MapInitialGuess {
  std::vector<core::Pose2> poses;            ///< one per step
  std::map<int, Eigen::Vector2d> landmarks;  ///< may miss some: first sightings fill them in
  /// Why the guess must not be used (empty: usable): the filter run that produced it failed the
  /// state health checks, or a value is not finite. See initialGuessProblem.
  std::string problem;
};

/// No usable initial guess (every one tried was rejected; the message lists why).
class InitialGuessError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A robot pose of the solution.
struct MapPose {
  double t = 0.0;
  core::Pose2 x = core::Pose2::Zero();
};

/// One continuation stage of the solve.
struct MapStage {
  double lateral_sigma = 0.0;
  int iterations = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  double time_s = 0.0;
  std::string brief_report;
};

struct MapSummary {
  std::string brief_report;   ///< Ceres' Summary::BriefReport() of the last stage
  std::string full_report;    ///< Ceres' Summary::FullReport() of the last stage
  bool usable = false;        ///< Summary::IsSolutionUsable() of the last stage
  bool converged = false;     ///< the last stage terminated with CONVERGENCE
  int iterations = 0;         ///< successful + unsuccessful steps, all stages
  double initial_cost = 0.0;  ///< 0.5 sum r^2 of the final problem at the initial guess
  double final_cost = 0.0;
  std::vector<MapStage> stages;
  int residuals = 0;               ///< residuals of the reduced problem
  int free_variables = 0;          ///< tangent-space dimension of the non-constant variables
  double solver_time_s = 0.0;      ///< wall time of ceres::Solve, all stages
  double init_time_s = 0.0;        ///< wall time of the initial guess (filter run)
  double covariance_time_s = 0.0;  ///< wall time of ceres::Covariance (0 if not asked)
  std::string solver;              ///< linearSolverName
  std::string init;                ///< "oc-ekf", "dead-reckoning", ...: the guess used
  /// Guesses tried before it and rejected, as "name: reason" (empty when the first was used).
  std::vector<std::string> init_rejected;
  bool first_pose_fixed = false;
  // Problem size.
  int odometry_factors = 0;
  int measurement_factors = 0;
  int known_priors = 0;
  int observations_without_id = 0;  ///< skipped: landmark_id < 0

  /// 2 cost / (residuals - free variables); NaN without degrees of freedom.
  double normalizedChi2() const;
};

struct MapResult {
  std::string source;                        ///< Recording::source
  std::vector<MapPose> poses;                ///< one per step, heading in (-pi, pi]
  std::map<int, Eigen::Vector2d> landmarks;  ///< every observed landmark
  /// With MapOptions::compute_covariance: marginal covariances of [x, y, phi] per pose (zero for
  /// a pose held constant) and of [x, y] per landmark.
  bool has_covariance = false;
  std::vector<Eigen::Matrix3d> pose_covariances;
  std::map<int, Eigen::Matrix2d> landmark_covariances;
  MapSummary summary;
};

/// Throws std::invalid_argument for a recording the solver cannot express (no steps, no models)
/// or invalid options; solveMap calls it first.
void validateMapProblem(const core::Recording& recording, const MapOptions& options);

/// The first max_poses steps of `recording` (and of its truth); all of it for -1.
core::Recording firstSteps(const core::Recording& recording, int max_poses);

/// The first non-finite pose or landmark of `guess` ("pose 12 is not finite"), or guess.problem
/// when that is set; empty when the guess is usable.
std::string initialGuessProblem(const MapInitialGuess& guess);
/// Initial guess by dead reckoning from START; no landmarks (first sightings fill them in).
MapInitialGuess deadReckoningGuess(const core::Recording& recording);

/// Solves the MAP problem from `guess` (options.init and options.max_poses ignored: the guess
/// must have one pose per step of `recording`). Throws std::invalid_argument for a recording the
/// solver cannot express (no steps, a measurement model other than range-bearing or Cartesian,
/// a guess of the wrong size or with non-finite values, invalid options), std::runtime_error if
/// Ceres rejects the options.
MapResult solveMap(const core::Recording& recording, const MapInitialGuess& guess,
                   const MapOptions& options);

}  // namespace ocslam::batch
