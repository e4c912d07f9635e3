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
// One concern per file, as GTSAM's ISAM2Params / ISAM2Result / ISAM2 / impl: the options and
// counters (batch/isam_like_options.h), the graph (batch/isam_graph.h), the block ordering
// (batch/isam_ordering.h), the Gauss-Newton driver (batch/isam_gauss_newton.h) with its stop
// rules (batch/isam_stop_rules.h) and Ceres fallback (batch/isam_ceres_fallback.h), the Kalman
// form of the rows (batch/isam_marginal_update.h); this class is the Estimator adapter.

#include <Eigen/Core>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ocslam/batch/isam_like_options.h"
#include "ocslam/estimators/estimator.h"

namespace ocslam::batch {

struct IsamGraph;  // batch/isam_graph.h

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
  /// Its batch steps' and covariance recoveries' CPU time (IsamLikeCounters::batch_cpu_s,
  /// covariance_cpu_s): the parts of its work it times itself.
  std::optional<estimators::CpuSplit> cpuSplit() const override;
  /// The newest pose's 3 x 3 marginal recovered from R (from its columns on, which only the
  /// landmarks initialised since follow; batch/covariance_recovery.h). Equals state().robotCov() to
  /// rounding at every step.
  Eigen::Matrix3d newestPoseMarginalFromFactor() const;

 private:
  /// The estimate stops being finite: the smoother stops, its robot pose NaN.
  void stop();
  /// Relinearise, reorder, refactorise, iterate (batch/isam_gauss_newton.h).
  void batchStep();
  /// The joint marginal of [newest pose; landmarks] from R's tail into the state.
  void recoverCovariance();

  IsamLikeOptions isam_;
  IsamLikeCounters isam_counters_;
  const std::map<int, core::KnownLandmark> no_known_landmarks_;  ///< without use_known_priors
  std::unique_ptr<IsamGraph> graph_;  ///< the factors, the variables and R
  bool stopped_ = false;              ///< the estimate stopped being finite: nothing is solved
  int counted_steps_ = 0;       ///< steps counted towards batch_every since the last batch step
  bool informative_ = false;    ///< the current step has added a measurement row
  Eigen::MatrixXd PHt_buffer_;  ///< the covariance update's reused n x 2 workspace: P H^T
};

}  // namespace ocslam::batch
