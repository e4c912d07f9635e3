#pragma once
// Isam16: what iSAM 1.6 (Kaess, Ranganathan, Dellaert, T-RO 2008), the library of the paper's
// iSAM column, does with the paper's "standard parameters": solving at every step, relinearising
// and reordering every 100 steps (docs/estimators.md, "iSAM 1.6 (isam-1.6)"; measured against
// isam-like: docs/results/isam-1.6.md). It runs on the factor graph and square-root machinery of
// isam-like (batch/isam_graph.h, batch/sparse_sqrt_information.h with its Givens rows,
// batch/covariance_recovery.h, batch/isam_marginal_update.h, batch/isam_gauss_newton.h) with
// iSAM 1.6's schedule and linearisation:
//   - one update per step k: the new pose starts at the previous pose's estimate composed with
//     the odometry, a new landmark at the new pose's starting value composed with the
//     measurement; a new variable's linearisation point is its starting value;
//   - a batch step when k % mod_batch == 0 (odometry-only steps counted): every factor is
//     relinearised at the current estimate, which becomes the linearisation point, the columns
//     are reordered and exactly one Gauss-Newton step is taken by the Cholesky of J^T J; R is
//     that factor and the estimate lin [+] step, so right after it the estimate and the
//     linearisation point differ by that step;
//   - otherwise only the new factors' rows, linearised at the linearisation point (old
//     variables) or the starting value (new ones), enter R by Givens rotations, with no
//     relinearisation and no reordering; when k % mod_solve == 0 the estimate is lin [+] R^-1 d
//     by back substitution, else the estimates stay (new variables at their starting values);
//   - pose 0 has iSAM's loader's prior: START, square-root information 100 I;
//   - the marginal of [newest pose; landmarks] is that of the current R, stale rows included:
//     recovered from R at a batch step (Kaess & Dellaert), and between batch steps kept equal
//     to it by the Kalman form of the same rows (unit noise, the rows' own Jacobians).
// The state (SlamState) is [newest pose; landmarks] with that joint marginal. The batch step of
// step k runs in the propagation to pose k, before step k's measurements, which then enter by
// Givens rotations at the batch step's linearisation point: where iSAM's batch step, run after
// them, linearises them, so R^T R and R^T d are the same. Where this differs from iSAM 1.6 in
// how (cost, never the numbers): docs/estimators.md.

#include <Eigen/Core>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ocslam/batch/isam16_options.h"
#include "ocslam/batch/isam_like_options.h"
#include "ocslam/estimators/estimator.h"

namespace ocslam::batch {

struct IsamGraph;  // batch/isam_graph.h

class Isam16 final : public estimators::Estimator {
 public:
  explicit Isam16(estimators::EstimatorOptions options, Isam16Options isam = {});
  ~Isam16() override;

  std::string name() const override { return "isam-1.6"; }
  void reset(const core::Recording& recording) override;
  void propagate(const ControlVec& o, const ControlCov& Q, double dt) override;
  estimators::ObservationOutcome observe(const core::Observation& obs) override;

  const Isam16Options& isamOptions() const { return isam_; }
  const Isam16Counters& isamCounters() const { return isam_counters_; }
  /// Isam16Counters as the replay reports them (JSON `counters`, -v).
  std::vector<std::pair<std::string, double>> workCounters() const override;
  /// Its batch steps' and marginals' CPU time (Isam16Counters::batch_cpu_s, covariance_cpu_s);
  /// the Givens rows' and back substitutions' are in workCounters().
  std::optional<estimators::CpuSplit> cpuSplit() const override;

 private:
  bool batchStepAt(int k) const { return k % isam_.mod_batch == 0; }
  /// Whether step k ends with the estimate solved (a batch step or k % mod_solve == 0).
  bool solvesAt(int k) const { return batchStepAt(k) || k % isam_.mod_solve == 0; }
  /// The estimate stops being finite: the estimator stops, its robot pose NaN.
  void stop();
  /// Relinearise at the estimate, reorder, one Gauss-Newton step; the marginal from R.
  void batchStep();
  /// Every variable at R's solution (the full back substitution of iSAM's update).
  void solveEveryVariable();
  /// The newest pose and the landmarks at R's solution (back substitution of R's trailing rows
  /// from the newest pose on), into the state; only the newest pose if `newest_only` and the
  /// rest of the solution is current.
  void solveState(bool newest_only);

  Isam16Options isam_;
  Isam16Counters isam_counters_;
  IsamLikeOptions step_options_;    ///< the batch step's factorisation and stiff sigma
  IsamLikeCounters step_counters_;  ///< the batch step driver's own counts
  const std::map<int, core::KnownLandmark> no_known_landmarks_;  ///< no KNOWN priors
  std::unique_ptr<IsamGraph> graph_;  ///< the factors, the variables and R
  bool stopped_ = false;              ///< the estimate stopped being finite: nothing is solved
  /// R's solution in the graph's delta is current for every trailing column (the landmarks'):
  /// no measurement row has entered R since the last back substitution.
  bool solution_current_ = true;
  Eigen::MatrixXd PHt_buffer_;  ///< the marginal update's reused n x 2 workspace: P H^T
};

}  // namespace ocslam::batch
