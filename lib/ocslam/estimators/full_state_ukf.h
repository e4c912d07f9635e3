#pragma once
// FullStateUkf: the naive UKF the paper improves on: every transform draws sigma points over
// the whole state (propagation over [x; o], update over x, initialisation over [x; z]) with
// n + kappa = 3 for its own n, so each step costs a Cholesky factorisation of the full
// covariance: O(n^3). It is the cubic baseline; by Lemma IV.1 it gives the same means and
// covariances as ConstantSizeUkf when the observed states lead the state vector.

#include "ocslam/estimators/estimator.h"

namespace ocslam::estimators {

class FullStateUkf final : public Estimator {
 public:
  explicit FullStateUkf(EstimatorOptions options = {}) : Estimator(options) {}
  std::string name() const override { return "full-ukf"; }
  void propagate(const ControlVec& o, const ControlCov& Q, double dt,
                 const std::vector<int>& next_ids) override;
  ObservationOutcome observe(const core::Observation& obs) override;

 private:
  Eigen::MatrixXd X_, Y_;  // sigma and regression points, reused
};

}  // namespace ocslam::estimators
