#pragma once
// The options of the incremental smoother (IsamLikeOptions, IsamFactorization) and its work
// counters (IsamLikeCounters), as GTSAM's ISAM2Params and ISAM2Result beside ISAM2
// (docs/estimators.md, "Incremental smoothing (isam-like)").

#include <vector>

namespace ocslam::batch {

/// How a batch step factorises the relinearised J (batch/sparse_sqrt_information.h).
enum class IsamFactorization {
  kAuto,  ///< every iteration by Cholesky of J^T J with no stiff odometry direction, else by QR
  kQr,    ///< always the QR of J
  /// Always the Cholesky of J^T J (QR only where it is not positive definite), as iSAM 1.6's
  /// batch step: the default. With a stiff odometry direction its rounding reaches the
  /// marginals (at most 0.33 % on the raw Victoria Park log; docs/estimators.md).
  kCholesky,
  /// The Gauss-Newton iterations by Cholesky of J^T J, then, when an odometry factor has a stiff
  /// direction, one QR of J at the converged linearisation for the factor that is kept (the
  /// marginals' accuracy of kQr at fewer QR factorisations).
  kCholeskyThenQr,
};

struct IsamLikeOptions {
  /// N: batch step period in steps (iSAM: 100); with count_informative_steps only the steps
  /// that add a measurement row count towards it.
  int batch_every = 100;
  /// Odometry-only steps add rows exact at their linearisation point (the new pose sits at the
  /// prediction) and move no estimate, so they make no row staler: they do not count towards
  /// batch_every (docs/estimators.md, "Incremental smoothing (isam-like)").
  bool count_informative_steps = true;
  /// A batch step at the latest this many steps after the last one, whatever the count: it
  /// bounds R's chain (1 + max_period poses, 3 rows of 6 + 2M entries each) and its memory.
  int max_period = 1000;
  /// Batch step also when the tail of R (batch/sparse_sqrt_information.h) has more than
  /// fill_factor times the non-zeros it had after the last batch step (<= 0: never).
  double fill_factor = 0.0;
  IsamFactorization factorization = IsamFactorization::kCholesky;
  int gauss_newton_iterations = 20;  ///< per batch step, before falling back to Ceres
  /// Gauss-Newton has converged when no step component exceeds step_tolerance (m, rad), or
  /// when after a step below stall_step the cost no longer falls (its rounding floor).
  double step_tolerance = 1e-10;
  double stall_step = 1e-6;
  /// ... or when the distance to the optimum estimated from the contraction of two successive
  /// steps, rho / (1 - rho) |step| (m, rad), is at most `accuracy` (0: never by this rule).
  double accuracy = 1e-7;
  /// Chord iterations: once a Gauss-Newton step is at most this (m, rad), the following
  /// iterations of the batch step reuse its factor with each new gradient instead of
  /// refactorising (0: always refactorise). The estimate still converges to the batch MAP; the
  /// factor kept (and the marginals recovered from it) is the one of that linearisation.
  double relinearize_step = 1e-3;
  /// Gauss-Newton also stops when two successive steps do not contract (rho >= 1/2) and each
  /// changes the cost by at most this relative amount: the floor of the solve's rounding
  /// (0: never by this rule).
  double cost_floor = 1e-12;
  /// A step that raises the cost is halved up to this many times before Ceres takes over.
  int backtracking_halvings = 8;
  int full_iterations = 50;  ///< Ceres fallback: iterations per continuation stage
  /// Stiff sigma of the direction a rank-2 odometry covariance cannot move (batch/map_problem.h).
  double lateral_sigma = 1e-6;
  /// Ceres fallback's continuation: from lateral_sigma_start down by lateral_sigma_step.
  double lateral_sigma_start = 1e-2;
  double lateral_sigma_step = 100.0;
  double tiny_start_sigma = 1e-4;  ///< below it pose 0 is held at START (batch MAP's kAuto)
  /// Priors from the recording's KNOWN landmarks. Off by default: the filters do not use them
  /// (KNOWN positions only select the landmarks to score and anchor the batch MAP reference),
  /// and the paper's iSAM processed the same measurements as its filters, so the iSAM column
  /// must not know the map either (docs/estimators.md, "Incremental smoothing (isam-like)").
  bool use_known_priors = false;
};

/// Work counters of the smoother (beyond EstimatorCounters). CPU times are thread CPU time; the
/// incremental updates' time is the replay's estimator time minus these (docs/performance.md).
struct IsamLikeCounters {
  int batch_steps = 0;
  int fill_batch_steps = 0;  ///< of which triggered by fill, not by the period
  int gauss_newton_iterations = 0;
  int chord_iterations = 0;          ///< of which reused the last factor (relinearize_step)
  int backtracks = 0;                ///< steps halved because the cost rose (backtracking_halvings)
  int floor_stops = 0;               ///< batch steps stopped at the noise floor (cost_floor)
  int cholesky_factorizations = 0;   ///< batch-step factorisations by Cholesky of J^T J (not QR)
  int ceres_fallbacks = 0;           ///< batch steps whose Gauss-Newton failed: solved by Ceres
  int unconverged_solves = 0;        ///< batch steps that did not converge even so
  int covariance_failures = 0;       ///< batch steps whose recovered marginal was not finite
  int skipped_solves = 0;            ///< batch steps skipped: the estimate was not finite
  long long givens_rows = 0;         ///< rows eliminated into R incrementally
  long long back_substitutions = 0;  ///< of the newest pose, after each propagation
  int max_tail = 0;                  ///< largest tail of R (columns)
  long long max_nonzeros = 0;        ///< largest non-zero count of R
  double batch_cpu_s = 0;            ///< batch steps: relinearise, reorder, factorise, iterate
  double covariance_cpu_s = 0;       ///< covariance recovery at the batch steps
  std::vector<int> batch_steps_at;   ///< the step (pose index) of every batch step
  int last_batch_step = 0;           ///< the step of the last batch step (0: none yet)
};

/// Throws std::invalid_argument if `options` cannot run (a period below 1, a non-positive
/// tolerance or sigma, a continuation step not above 1).
void validate(const IsamLikeOptions& options);

}  // namespace ocslam::batch
