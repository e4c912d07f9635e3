#pragma once
// The options of the iSAM 1.6 estimator (Isam16Options: iSAM's Properties with its standard
// parameters, and its loader's pose-0 prior) and its work counters (Isam16Counters), beside
// batch/isam16.h (docs/estimators.md, "iSAM 1.6 (isam-1.6)").

#include <vector>

#include "ocslam/batch/isam_like_options.h"

namespace ocslam::batch {

/// iSAM 1.6's Properties::mod_batch default: relinearise and reorder every 100 steps.
inline constexpr int kIsam16ModBatch = 100;
/// iSAM 1.6's loader's pose-0 prior: square-root information 100 I.
inline constexpr double kIsam16Pose0SqrtInformation = 100.0;
/// The batch MAP's stiff lateral sigma (m; batch/map_problem.h, MapOptions::lateral_sigma).
inline constexpr double kIsam16LateralSigma = 1e-6;

struct Isam16Options {
  /// iSAM's Properties::mod_batch: a batch step (every factor relinearised at the current
  /// estimate, the columns reordered, exactly one Gauss-Newton step) at every step k with
  /// k % mod_batch == 0, odometry-only steps counted (steps 0, 100, 200, ...).
  int mod_batch = kIsam16ModBatch;
  /// Properties::mod_solve: between batch steps, every estimate by back substitution at the
  /// steps k with k % mod_solve == 0; the other steps keep the estimates they had (a new pose or
  /// landmark at its starting value). 1: the paper's "solving at every time step".
  int mod_solve = 1;
  /// iSAM's loader: a prior on pose 0 at START with square-root information
  /// pose0_sqrt_information * I (100: sigma 0.01 m, 0.01 m, 0.01 rad), whatever START's
  /// covariance (ocslam's isam-like and batch MAP use START's covariance or hold pose 0).
  double pose0_sqrt_information = kIsam16Pose0SqrtInformation;
  /// How a batch step factorises J: the Cholesky of J^T J, as iSAM 1.6 (CHOLMOD), with the QR
  /// of J only where J^T J is not positive definite in floating point (IsamFactorization).
  IsamFactorization factorization = IsamFactorization::kCholesky;
  /// Stiff sigma of the direction a rank-2 odometry covariance cannot move (batch/map_problem.h):
  /// iSAM's factors need a full-rank square-root information, as the batch MAP's.
  double lateral_sigma = kIsam16LateralSigma;
};

/// Work counters of the estimator (beyond EstimatorCounters). CPU times are thread CPU time
/// (core::threadCpuSeconds); together they are the estimator's time but for the bookkeeping of
/// the state (docs/performance.md).
struct Isam16Counters {
  int batch_steps = 0;               ///< batch steps taken (step 0's is a no-op: not counted)
  std::vector<int> batch_steps_at;   ///< the step of every batch step taken
  int cholesky_factorizations = 0;   ///< batch steps factorised by Cholesky of J^T J (else QR)
  int covariance_failures = 0;       ///< batch steps whose recovered marginal was not finite
  long long givens_rows = 0;         ///< rows eliminated into R by Givens rotations
  long long back_substitutions = 0;  ///< solves of the state's columns (newest pose, landmarks)
  long long full_back_substitutions = 0;  ///< solves of every column (before a batch step)
  int max_tail = 0;                       ///< largest tail of R (columns)
  long long max_nonzeros = 0;             ///< largest non-zero count of R
  double batch_cpu_s = 0;                 ///< batch steps: relinearise, reorder, factorise, step
  double givens_cpu_s = 0;                ///< new rows: linearise at lin, rotate into R
  double back_substitution_cpu_s = 0;     ///< back substitutions between batch steps
  /// Marginals: recovered from R at batch steps, the same rows' Kalman form between them.
  double covariance_cpu_s = 0;
};

/// Throws std::invalid_argument if `options` cannot run (a period below 1, a non-positive prior
/// or sigma).
void validate(const Isam16Options& options);

}  // namespace ocslam::batch
