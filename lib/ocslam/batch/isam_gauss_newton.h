#pragma once
// The Gauss-Newton driver of the incremental smoother's batch step (docs/estimators.md,
// "Incremental smoothing (isam-like)": "Batch step: the ordering", "the factorisation",
// "Relinearisation policy"): reorder (batch/isam_ordering.h), then iterate from the graph's
// current estimate to the batch MAP of the prefix, each iteration a new factorisation
// (batch/normal_equations.h: Cholesky of J^T J, or the QR of J) or, once the steps are small, a
// chord iteration with the last factor; halved steps where the cost rises; stop rules
// batch/isam_stop_rules.h; Ceres (batch/isam_ceres_fallback.h) if that fails. The factor kept
// in R is that of the last factorisation, with R's solution set to the final estimate.
// Internal to batch/isam_like*.cpp and batch/isam16.cpp.

#include <Eigen/SparseCore>
#include <vector>

#include "ocslam/batch/isam_graph.h"
#include "ocslam/batch/isam_like_options.h"
#include "ocslam/batch/isam_ordering.h"
#include "ocslam/batch/isam_stop_rules.h"

namespace ocslam::batch {

enum class IsamSolveOutcome {
  kConverged,    ///< Gauss-Newton or Ceres converged; R holds the final factor
  kUnconverged,  ///< Ceres did not converge either; R holds the factor at its estimate
  kFailed,       ///< no factor could be kept (not finite): the smoother must stop
};

class IsamGaussNewton {
 public:
  /// A batch step on `graph` (every variable at R's full solution) with `options`, counting
  /// into `counters`. All three must outlive it.
  IsamGaussNewton(IsamGraph* graph, const IsamLikeOptions& options, IsamLikeCounters* counters);

  /// Reorders, iterates, keeps the factor; on kConverged and kUnconverged every variable holds
  /// the final estimate (lin [+] delta).
  IsamSolveOutcome solve();
  /// Reorders and takes exactly one Gauss-Newton step from the current estimate, as iSAM 1.6's
  /// batch step (batch/isam16.h): every factor linearised at the current estimate, which becomes
  /// R's linearisation point, one factorisation (the options' IsamFactorization), the step kept
  /// as R's solution and applied (every variable at lin [+] delta). kFailed if the step or the
  /// factor is not finite (nothing else is returned).
  IsamSolveOutcome singleStep();

 private:
  /// Ordering, the rows, the normal equations' pattern (and CHOLMOD's analysis), the stiff sigma.
  void prepare();
  /// The normal equations' pattern (the gradient of every iteration) and, for the Cholesky,
  /// CHOLMOD's symbolic analysis, once per ordering.
  void setPattern();
  /// Gauss-Newton from the current estimate; true if a stop rule held and the factor was kept.
  bool iterate();
  /// Halves the step from `from` to `to` until `rules` accept the cost, at most
  /// backtracking_halvings times; the cost reached in *cost. False if they never do.
  bool backtrack(const GaussNewtonStopRules& rules, const std::vector<double>& from,
                 const std::vector<double>& to, double* cost);
  /// Every factor linearised at the current estimate: the gradient g = J^T b (b = -r) always;
  /// with `factor`, also H = J^T J (Cholesky) or J itself (QR). False if not finite.
  bool linearize(double* cost, bool factor);
  /// A Gauss-Newton step from a new factorisation at the current estimate (lin := estimate,
  /// delta := step), Cholesky of H or QR of J. False if not finite or not factorisable.
  bool factorAndSolve(double* cost);
  /// The factor as R (lin its linearisation point), with d set so that R's solution is the
  /// estimate lin [+] delta.
  bool keepFactor();
  /// Whether batch steps factorise by Cholesky of J^T J (IsamFactorization).
  bool useCholesky() const;
  /// Whether the factor kept at the end of a batch step is the QR of J (IsamFactorization).
  bool keepQrFactor() const;

  IsamGraph& g_;
  const IsamLikeOptions& options_;
  IsamLikeCounters& counters_;
  IsamOrdering ordering_;
  bool cholesky_ = false;  ///< this batch step factorises by Cholesky (until it is not PD)
  int rows_ = 0;           ///< the factors' rows
  std::vector<Eigen::Triplet<double>> triplets_;  ///< J's entries (QR)
  Eigen::VectorXd b_, step_;                      ///< -r (QR); a chord iteration's step
  Eigen::SparseMatrix<double> J_;                 ///< the whitened Jacobian (QR)
  IsamGraph::Linearization l_;                    ///< one factor's linearisation, reused
};

}  // namespace ocslam::batch
