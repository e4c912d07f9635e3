// Two rules of the filter loop checked against values found independently of the code: the
// Mahalanobis innovation gate (EstimatorOptions::gate) against a published chi-square table,
// and the OC-EKF's constrained robot point p*_R (docs/estimators.md, the OC-EKF row) against
// a dense solve of its constrained least-squares problem.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <array>
#include <cmath>
#include <memory>

#include "ocslam/core/chi_square.h"
#include "ocslam/estimators/ekf.h"
#include "ocslam/models/range_bearing_model.h"
#include "ocslam/models/unicycle_model.h"
#include "ocslam/registry/estimator_registry.h"
#include "test_recordings.h"

namespace ocslam {
namespace {

core::Observation rangeBearing(int id, double range, double bearing) {
  core::Observation o;
  o.landmark_id = id;
  o.z = Eigen::Vector2d(range, bearing);
  o.R = Eigen::Vector2d(0.01, 1e-4).asDiagonal();
  return o;
}

// ---- the innovation gate ---------------------------------------------------------------------

TEST(ChiSquare, QuantilesMatchThePublishedTable) {
  // Bar-Shalom et al., Estimation with Applications, Table 1.5.4-1 (and any chi-square table).
  EXPECT_NEAR(core::chiSquareQuantile(0.99, 2), 9.2103, 5e-5);
  EXPECT_NEAR(core::chiSquareQuantile(0.95, 2), 5.9915, 5e-5);
  EXPECT_NEAR(core::chiSquareQuantile(0.99, 1), 6.6349, 5e-5);
  EXPECT_NEAR(core::chiSquareQuantile(0.95, 1), 3.8415, 5e-5);
  // Two degrees of freedom in closed form: F(x) = 1 - exp(-x / 2), so x_p = -2 ln(1 - p).
  EXPECT_NEAR(core::chiSquareQuantile(0.997, 2), -2.0 * std::log(0.003), 1e-9);
}

/// The innovation covariance of a measurement `obs` of landmark `id` in a Std-EKF's current
/// state: S = H P H^T + R with H at the current estimates (21).
Eigen::Matrix2d innovationCovariance(const estimators::Estimator& est, int id,
                                     const core::Observation& obs) {
  const estimators::SlamState& s = est.state();
  const int li = estimators::SlamState::index(s.slotOf(id));
  MeasJacRobot H_R;
  MeasJacLandmark H_L;
  models::RangeBearingModel().jacobians(s.robot()(2),
                                        s.landmark(s.slotOf(id)) - s.robot().head<2>(), &H_R, &H_L);
  Eigen::Matrix<double, 2, 5> H;
  H << H_R, H_L;
  Eigen::Matrix<double, 5, 5> P;
  const std::array<int, 5> idx = {0, 1, 2, li, li + 1};
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) P(i, j) = s.cov()(idx[i], idx[j]);
  return H * P * H.transpose() + Eigen::Matrix2d(obs.R);
}

TEST(InnovationGate, RejectsBeyondTheChiSquareQuantileAndAcceptsWithin) {
  core::Recording rec = testing::straightLine(1);
  estimators::EstimatorOptions opt;
  opt.gate = true;
  opt.gate_probability = 0.99;  // threshold chi2_0.99(2) = 9.2103 (the table above)
  auto est = registry::makeEstimator("std-ekf", opt);
  est->reset(rec);
  ASSERT_EQ(est->observe(rangeBearing(4, 5.0, 0.3)), estimators::ObservationOutcome::kInitialized);
  const Eigen::Vector2d z_hat =
      models::RangeBearingModel().predict(est->state().robot(), est->state().landmark(0));
  const Eigen::Matrix2d S = innovationCovariance(*est, 4, rangeBearing(4, 5.0, 0.3));
  const Eigen::Matrix2d L = S.llt().matrixL();
  // nu = sqrt(d2) L e with |e| = 1 has nu^T S^-1 nu = d2.
  const Eigen::Vector2d e = Eigen::Vector2d(0.6, 0.8);
  auto at = [&](double d2) {
    const Eigen::Vector2d nu = std::sqrt(d2) * L * e;
    return rangeBearing(4, z_hat(0) + nu(0), z_hat(1) + nu(1));
  };
  const Eigen::VectorXd x0 = est->state().mean();
  // Just beyond the table's 9.2103: rejected, counted, the state untouched.
  EXPECT_EQ(est->observe(at(9.215)), estimators::ObservationOutcome::kRejected);
  EXPECT_EQ(est->counters().outliers_rejected, 1);
  EXPECT_EQ(est->counters().updates, 0);
  EXPECT_EQ(est->state().mean(), x0);
  // A huge innovation (a 100 m range error): rejected.
  EXPECT_EQ(est->observe(rangeBearing(4, z_hat(0) + 100.0, z_hat(1))),
            estimators::ObservationOutcome::kRejected);
  EXPECT_EQ(est->counters().outliers_rejected, 2);
  // Just within: accepted.
  EXPECT_EQ(est->observe(at(9.205)), estimators::ObservationOutcome::kUpdated);
  EXPECT_EQ(est->counters().outliers_rejected, 2);
  EXPECT_EQ(est->counters().updates, 1);
  EXPECT_NE(est->state().mean(), x0);

  // Without the gate the huge innovation is applied.
  auto open = registry::makeEstimator("std-ekf", {});
  open->reset(rec);
  open->observe(rangeBearing(4, 5.0, 0.3));
  EXPECT_EQ(open->observe(rangeBearing(4, z_hat(0) + 100.0, z_hat(1))),
            estimators::ObservationOutcome::kUpdated);
  EXPECT_EQ(open->counters().outliers_rejected, 0);
}

TEST(InnovationGate, EveryEstimatorRejectsAHugeInnovationOnlyWithTheGate) {
  core::Recording rec = testing::straightLine(1);
  for (const std::string name : {"std-ekf", "oc-ekf", "std-ukf", "oc-ukf"}) {
    SCOPED_TRACE(name);
    for (const bool gate : {true, false}) {
      estimators::EstimatorOptions opt;
      opt.gate = gate;
      auto est = registry::makeEstimator(name, opt);
      est->reset(rec);
      ASSERT_EQ(est->observe(rangeBearing(4, 5.0, 0.3)),
                estimators::ObservationOutcome::kInitialized);
      EXPECT_EQ(est->observe(rangeBearing(4, 5.02, 0.301)),
                estimators::ObservationOutcome::kUpdated);  // well within any gate
      EXPECT_EQ(est->observe(rangeBearing(4, 105.0, 0.3)),
                gate ? estimators::ObservationOutcome::kRejected
                     : estimators::ObservationOutcome::kUpdated);
      EXPECT_EQ(est->counters().outliers_rejected, gate ? 1 : 0);
    }
  }
}

// ---- the OC-EKF's constrained robot point --------------------------------------------------

/// p*_R from Phi_R(p*_R, p_end) = [[I2, J (p_end - p*_R)], [0, 1]].
Eigen::Vector2d startPoint(const Eigen::Matrix3d& Phi_R, const Eigen::Vector2d& p_end) {
  return Eigen::Vector2d(p_end.x() - Phi_R(1, 2), p_end.y() + Phi_R(0, 2));
}

TEST(OcEkf, ConstrainedRobotPointSolvesItsLeastSquaresProblem) {
  // Two landmarks mapped at pose 0 from (0, 0, 0): n_L1 = (4, 0), n_L2 = (0, 3). At pose 1 the
  // robot is predicted at (1, 0); landmark 1's update moves the robot and both landmarks
  // off their nullspace entries, so the next p*_R differs from the estimate.
  core::Recording rec = testing::straightLine(3);
  rec.steps[0].observations = {rangeBearing(1, 4.0, 0.0), rangeBearing(2, 3.0, core::kPi / 2)};
  rec.steps[1].observations = {rangeBearing(1, 3.2, 0.05)};
  estimators::EstimatorOptions opt;
  opt.log_jacobians = true;
  estimators::Ekf oc(estimators::LinearizationPoint::kObservabilityConstrained, opt);
  oc.reset(rec);
  for (const auto& o : rec.steps[0].observations) oc.observe(o);
  oc.setUpcomingLandmarkIds({1});
  oc.propagate(rec.steps[0].control, rec.steps[0].Q, 1.0);
  // Pose 0 had no update, so p*_R = p_{R,0|0} = (0, 0) and D_0 = 0: n_R,1 = p_{R,1|0}.
  EXPECT_LT(startPoint(oc.jacobianLog().back().Phi_R, oc.state().robot().head<2>()).norm(), 1e-15);
  const Eigen::Vector2d n_R(oc.state().robot().head<2>());
  EXPECT_LT((n_R - Eigen::Vector2d(1, 0)).norm(), 1e-15);
  oc.observe(rec.steps[1].observations[0]);
  const estimators::SlamState s = oc.state();  // x_{1|1}
  ASSERT_EQ(s.landmarkCount(), 2);

  // The problem of docs/estimators.md: min |p*_R - p_R|^2 + sum_i |p*_Li - p_Li|^2 subject to
  // p*_Li - p*_R = n_Li - n_R, over O = {1, 2}, as a dense KKT system in (p*_R, p*_L1, p*_L2).
  const Eigen::Vector2d c1 = Eigen::Vector2d(4, 0) - n_R, c2 = Eigen::Vector2d(0, 3) - n_R;
  Eigen::Matrix<double, 10, 10> K = Eigen::Matrix<double, 10, 10>::Zero();
  Eigen::Matrix<double, 10, 1> b = Eigen::Matrix<double, 10, 1>::Zero();
  K.topLeftCorner<6, 6>() = 2.0 * Eigen::Matrix<double, 6, 6>::Identity();
  b.segment<2>(0) = 2.0 * s.robot().head<2>();
  b.segment<2>(2) = 2.0 * s.landmark(s.slotOf(1));
  b.segment<2>(4) = 2.0 * s.landmark(s.slotOf(2));
  for (int i = 0; i < 2; ++i) {  // constraint rows: p*_Li - p*_R = c_i
    K.block<2, 2>(6 + 2 * i, 0) = -Eigen::Matrix2d::Identity();
    K.block<2, 2>(6 + 2 * i, 2 + 2 * i) = Eigen::Matrix2d::Identity();
    b.segment<2>(6 + 2 * i) = i == 0 ? c1 : c2;
  }
  K.topRightCorner<6, 4>() = K.bottomLeftCorner<4, 6>().transpose();
  const Eigen::Matrix<double, 10, 1> sol =
      Eigen::FullPivLU<Eigen::Matrix<double, 10, 10>>(K).solve(b);
  const Eigen::Vector2d p_star = sol.head<2>();
  ASSERT_GT((p_star - s.robot().head<2>()).norm(), 1e-3);  // the constraint is active

  // Duplicates and an unmapped id in the next step's list change nothing.
  estimators::Ekf copy = oc;
  oc.setUpcomingLandmarkIds({2, 1, 7, 1});
  oc.propagate(rec.steps[1].control, rec.steps[1].Q, 1.0);
  EXPECT_LT(
      (startPoint(oc.jacobianLog().back().Phi_R, oc.state().robot().head<2>()) - p_star).norm(),
      1e-12);
  // With no mapped landmark measured next, p*_R is the estimate itself (the Std-EKF's point).
  copy.setUpcomingLandmarkIds({7});
  copy.propagate(rec.steps[1].control, rec.steps[1].Q, 1.0);
  EXPECT_LT((startPoint(copy.jacobianLog().back().Phi_R, copy.state().robot().head<2>()) -
             s.robot().head<2>())
                .norm(),
            1e-12);
}

}  // namespace
}  // namespace ocslam
