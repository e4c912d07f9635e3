#pragma once
// FullStateUkf: the naive UKF the paper improves on: every transform draws sigma points over
// the whole state (propagation over [x; o], update over x, initialisation over [x; z]) with
// n + kappa = 3 for its own n, so each step costs a Cholesky factorisation of the full
// covariance: O(n^3). It is the cubic baseline; by Lemma IV.1 it gives the same means and
// covariances as ConstantSizeUkf when the observed states lead the state vector.
//
// Kept cubic and faithful, without wasted constant factors: the factorisation and the n x n
// moments are Eigen's blocked LLT and GEMM, on workspaces reused from step to step (they are
// reallocated only when n grows), and no cross-covariance is formed that the step does not use.

#include <Eigen/Cholesky>

#include "ocslam/estimators/estimator.h"

namespace ocslam::estimators {

struct UnscentedWeights;

class FullStateUkf final : public Estimator {
 public:
  explicit FullStateUkf(EstimatorOptions options = {}) : Estimator(options) {}
  std::string name() const override { return "full-ukf"; }
  void propagate(const ControlVec& o, const ControlCov& Q, double dt) override;
  ObservationOutcome observe(const core::Observation& obs) override;

 private:
  /// Buffers of one kind of transform. Propagation and update keep their own, so their sizes
  /// (n + n_o and n) do not alternate in one set of matrices, which would reallocate, and
  /// page-fault, every buffer at every step; the (rare) initialisation borrows the propagation's.
  struct Workspace {
    Eigen::VectorXd mean, y_bar;
    Eigen::MatrixXd scaled, L, X, Y, dYw, dX, Pyy, Pyx, Pxz;
    Eigen::LLT<Eigen::MatrixXd> llt;
  };
  /// Sigma points (25) of N(ws.mean, ws.scaled / (n + kappa)) into ws.X, from the lower
  /// Cholesky factor of ws.scaled (= (n + kappa) P), with choleskyWithJitter's retries if it
  /// fails. Returns the number of jitter retries.
  static int drawSigmaPoints(Workspace& ws);
  /// ws.y_bar and ws.Pyy of ws.Y (6)-(7), and ws.Pyx against ws.X (8) if `cross`; ws.Y is
  /// left centred (Y - y_bar 1^T).
  static void moments(Workspace& ws, const UnscentedWeights& w, bool cross);

  Workspace propagation_, update_;
};

}  // namespace ocslam::estimators
