#pragma once
// IsamLike: a causal incremental smoother in the way of iSAM (Kaess, Ranganathan, Dellaert,
// T-RO 2008), the iSAM column of the paper's Tables I, III and IV (docs/estimators.md,
// "Incremental smoothing (isam-like)"; how it differs from iSAM 1.6: docs/results/isam-like.md).
// It keeps the whole factor graph of the batch MAP problem (batch/factors.h: START prior,
// odometry, range-bearing or Cartesian measurements, KNOWN priors: every pose and landmark a
// variable) as a square-root information factor R (batch/sparse_sqrt_information.h), and, like
// the paper's iSAM run, reports the current-state estimate at every step, never a smoothed past:
//   - every step adds its odometry and measurement rows, whitened Jacobians at the current
//     estimate, and eliminates them into R by Givens rotations; a new pose enters after the
//     last pose, before the landmark block, a new landmark at the block's end, so a row costs
//     O(M^2) however many poses passed since the batch step; the newest pose comes from back
//     substitution, and after a measurement the state's Kalman form of the same row, which is
//     R's solution for the newest pose and the landmarks;
//   - a batch step once `batch_every` steps (N = 100, as iSAM) that added a measurement row
//     have passed, or `max_period` steps in all, or (optional) when the tail of R has grown past
//     `fill_factor` times its size after the last batch step: every factor is relinearised at
//     the current estimate, the columns reordered (CCOLAMD: the older poses by fill, then the
//     newest pose, the landmarks last) and R refactorised (batch/normal_equations.h: Cholesky
//     of J^T J as iSAM 1.6, CHOLMOD's analysis once per batch step; SuiteSparseQR of J as an
//     option, IsamFactorization); Gauss-Newton (chord iterations once the steps are small, halved
//     steps where the cost rises) iterates until the contraction of its steps puts the estimate
//     within `accuracy` of the optimum (Ceres' Levenberg-Marquardt with the lateral-sigma
//     continuation only if that fails), so the estimate after a batch step is the batch MAP of
//     the prefix;
//   - the joint marginal of [newest pose; landmarks] is recovered from R at each batch step by
//     the recursion of Kaess & Dellaert (batch/covariance_recovery.h); between batch steps it is
//     updated by the same rows that enter R (the rank-2 forms of (21)-(24), (32)-(33), (49)-(51)
//     with the factors' own whitened Jacobians), which equals the marginal of the current R.
// The state (SlamState) is therefore [newest pose; landmarks] with its full joint marginal
// covariance. Ceres (only for a failed Gauss-Newton) runs single-threaded.

#include <Eigen/SparseCore>
#include <map>
#include <memory>
#include <vector>

#include "ocslam/estimators/estimator.h"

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

class IsamLike final : public estimators::Estimator {
 public:
  explicit IsamLike(estimators::EstimatorOptions options, IsamLikeOptions isam = {});
  ~IsamLike() override;

  std::string name() const override { return "isam-like"; }
  void reset(const core::Recording& recording) override;
  void propagate(const ControlVec& o, const ControlCov& Q, double dt) override;
  estimators::ObservationOutcome observe(const core::Observation& obs) override;

  const IsamLikeOptions& isamOptions() const { return isam_; }
  const IsamLikeCounters& isamCounters() const { return isam_counters_; }
  /// IsamLikeCounters as the replay reports them (JSON `counters`, -v).
  std::vector<std::pair<std::string, double>> workCounters() const override;
  /// The newest pose's 3 x 3 marginal recovered from R (from its columns on, which only the
  /// landmarks initialised since follow; batch/covariance_recovery.h). Equals state().robotCov() to
  /// rounding at every step.
  Eigen::Matrix3d newestPoseMarginalFromFactor() const;
  /// The joint marginal of R's whole tail (its columns in R's order), from R.
  Eigen::MatrixXd tailMarginalFromFactor() const;

 private:
  struct Graph;  // the factors, the variables and R (isam_like.cpp)
  void batchStep();
  bool gaussNewton();
  /// Whether batch steps factorise by Cholesky of J^T J (IsamFactorization).
  bool useCholesky() const;
  /// Whether the factor kept at the end of a batch step is the QR of J (IsamFactorization).
  bool keepQrFactor() const;
  void recoverCovariance();

  IsamLikeOptions isam_;
  IsamLikeCounters isam_counters_;
  const std::map<int, core::KnownLandmark> no_known_landmarks_;  ///< without use_known_priors
  std::unique_ptr<Graph> graph_;
  bool stopped_ = false;        ///< the estimate stopped being finite: nothing is solved
  int counted_steps_ = 0;       ///< steps counted towards batch_every since the last batch step
  bool informative_ = false;    ///< the current step has added a measurement row
  Eigen::MatrixXd PHt_buffer_;  ///< the covariance update's reused n x 2 workspace: P H^T
};

}  // namespace ocslam::batch
