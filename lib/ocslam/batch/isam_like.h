#pragma once
// IsamLike: a causal incremental smoother, the iSAM column of the paper's Tables I, III and IV
// (docs/estimators.md, "Incremental smoothing (isam-like)"). It keeps the whole factor graph of
// the batch MAP problem (batch/factors.h: START prior, odometry, range-bearing or Cartesian
// measurements, KNOWN priors: every pose and landmark a variable) and, like the paper's iSAM
// run, reports the current-state estimate at every step, never a smoothed past:
//   - every `resolve_every` steps (N = 100, the paper's iSAM setting) the whole problem is
//     re-solved from the current estimate (Levenberg-Marquardt, sparse Cholesky), and the joint
//     marginal covariance of [newest pose; landmarks] (all past poses marginalised) is computed
//     by ceres::Covariance;
//   - between re-solves each new factor is absorbed incrementally: the new pose is predicted by
//     the motion model, its marginal (and cross terms) propagated (32)-(33); each measurement is
//     one Gauss-Newton step on the newest pose and the landmarks against that marginal prior,
//     i.e. the update (21)-(24) with H at the current estimate; a new landmark is initialised by
//     (42) and the augmentation (49)-(51). The graph's values follow, so the next re-solve starts
//     from the current estimate.
// The state (SlamState) is therefore [newest pose; landmarks] with its full joint marginal
// covariance, exact after each re-solve. Ceres runs single-threaded here, so Monte-Carlo
// threads can run several smoothers at once. Two runs of the same input agree only to about
// 1e-15 (seen from the fifth re-solve on; the cause, probably inside the sparse QR behind
// ceres::Covariance, is not found): the smoother is not covered by the byte-identical
// determinism promise of docs/reliability.md.

#include <memory>
#include <vector>

#include "ocslam/estimators/estimator.h"

namespace ocslam::batch {

struct IsamLikeOptions {
  int resolve_every = 100;  ///< N: full re-solve period in steps (paper's iSAM: 100)
  int full_iterations = 50;
  /// Stiff sigma of the direction a rank-2 odometry covariance cannot move (batch/map_problem.h).
  double lateral_sigma = 1e-6;
  /// Continuation of each re-solve: from lateral_sigma_start down by lateral_sigma_step per stage.
  double lateral_sigma_start = 1e-2;
  double lateral_sigma_step = 100.0;
  double tiny_start_sigma = 1e-4;  ///< below it pose 0 is held at START (batch MAP's kAuto)
};

/// Work counters of the smoother (beyond EstimatorCounters).
struct IsamLikeCounters {
  int full_solves = 0;
  int unconverged_solves = 0;         ///< re-solves whose last stage stopped without CONVERGENCE
  int covariance_failures = 0;        ///< re-solves after which ceres::Covariance failed
  int skipped_solves = 0;             ///< re-solves skipped: the estimate was not finite
  double full_solve_cpu_s = 0;        ///< thread CPU time of the full re-solves
  double covariance_cpu_s = 0;        ///< thread CPU time of ceres::Covariance
  std::vector<int> full_solve_steps;  ///< the step (pose index) of every full re-solve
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

 private:
  struct Graph;  // the Ceres problem and the factor bookkeeping (isam_like.cpp)
  void copyStateToGraph();
  void fullSolve();
  void copyNewestPoseToState();

  IsamLikeOptions isam_;
  IsamLikeCounters isam_counters_;
  std::unique_ptr<Graph> graph_;
  bool stopped_ = false;        ///< the estimate stopped being finite: Ceres is no longer called
  Eigen::MatrixXd PHt_buffer_;  ///< the incremental update's reused n x 2 workspace: P H^T
};

}  // namespace ocslam::batch
