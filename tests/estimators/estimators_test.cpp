// Estimator tests: Lemma IV.1 (constant-size UKF == full-state UKF on a small state), the
// OC-UKF's constrained regression, the observability of every estimator's linearised system
// (Section V-B), and one invariant suite run against every estimator.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <random>

#include "ocslam/estimators/constant_size_ukf.h"
#include "ocslam/estimators/full_state_ukf.h"
#include "ocslam/estimators/unscented_transform.h"
#include "ocslam/eval/observability.h"
#include "ocslam/models/range_bearing_model.h"
#include "ocslam/models/unicycle_model.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/replay/replay_engine.h"
#include "ocslam/sim/simulator.h"

namespace ocslam {
namespace {

using estimators::ConstantSizeUkf;
using estimators::EstimatorOptions;
using estimators::FullStateUkf;

core::Recording smallRecording() {
  core::Recording rec;
  rec.motion = std::make_shared<models::UnicycleModel>();
  rec.measurement = std::make_shared<models::RangeBearingModel>();
  rec.start = core::Pose2(0.5, -0.2, 0.3);
  rec.start_cov = Eigen::Vector3d(0.04, 0.09, 0.01).asDiagonal();
  rec.start_cov(0, 1) = rec.start_cov(1, 0) = 0.01;
  return rec;
}

core::Observation rangeBearing(int id, double r, double b, double sr, double sb) {
  core::Observation o;
  o.landmark_id = id;
  o.z.resize(2);
  o.z << r, b;
  o.R.resize(2, 2);
  o.R << sr * sr, 0, 0, sb * sb;
  return o;
}

void expectSameState(const estimators::SlamState& a, const estimators::SlamState& b,
                     const char* where) {
  ASSERT_EQ(a.dim(), b.dim()) << where;
  EXPECT_LT((a.mean() - b.mean()).cwiseAbs().maxCoeff(), 1e-9) << where;
  EXPECT_LT((a.cov() - b.cov()).cwiseAbs().maxCoeff(), 1e-9) << where;
}

// Lemma IV.1: with the observed states leading the state vector, sampling only them gives the
// full-state UKF's mean and covariance, and the full-state regression is [A_1, 0].
TEST(LemmaIV1, ConstantSizeUkfMatchesFullStateUkfOnSmallState) {
  const core::Recording rec = smallRecording();
  EstimatorOptions opt;
  opt.log_jacobians = true;
  ConstantSizeUkf small(estimators::RegressionPolicy::kStandard, opt);
  FullStateUkf full(opt);
  small.reset(rec);
  full.reset(rec);
  ControlVec o(2);
  o << 0.8, 0.2;
  ControlCov Q(2, 2);
  Q << 0.01, 0, 0, 0.004;

  // Landmark 0 is initialised and updated; landmarks 1 and 2 sit behind it in the state.
  small.observe(rangeBearing(0, 3.0, 0.4, 0.3, 0.1));
  full.observe(rangeBearing(0, 3.0, 0.4, 0.3, 0.1));
  expectSameState(small.state(), full.state(), "initialisation of landmark 0");
  small.observe(rangeBearing(1, 4.0, -0.9, 0.4, 0.1));
  full.observe(rangeBearing(1, 4.0, -0.9, 0.4, 0.1));
  expectSameState(small.state(), full.state(), "initialisation of landmark 1");
  for (int k = 0; k < 4; ++k) {
    small.propagate(o, Q, 1.0);
    full.propagate(o, Q, 1.0);
    expectSameState(small.state(), full.state(), "propagation");
    small.observe(rangeBearing(0, 2.6 - 0.3 * k, 0.2 + 0.3 * k, 0.25, 0.08));
    full.observe(rangeBearing(0, 2.6 - 0.3 * k, 0.2 + 0.3 * k, 0.25, 0.08));
    expectSameState(small.state(), full.state(), "update of landmark 0");
  }
  small.observe(rangeBearing(2, 5.0, 1.1, 0.5, 0.1));
  full.observe(rangeBearing(2, 5.0, 1.1, 0.5, 0.1));
  expectSameState(small.state(), full.state(), "initialisation of landmark 2");

  // The inferred Jacobians: the full-state regression of the next propagation over [x; o] has
  // robot rows [Phi_R, 0, G_R] with the constant-size Phi_R.
  const estimators::SlamState& s = full.state();
  const int n = s.dim(), N = n + 2;
  Eigen::VectorXd mean(N);
  mean << s.mean(), o;
  Eigen::MatrixXd Pxx = Eigen::MatrixXd::Zero(N, N);
  Pxx.topLeftCorner(n, n) = s.cov();
  Pxx.bottomRightCorner(2, 2) = Q;
  const auto w = estimators::unscentedWeights(N);
  Eigen::MatrixXd X;
  estimators::drawSigmaPoints(mean, Pxx, w, &X);
  Eigen::MatrixXd Y(3, X.cols());
  for (int i = 0; i < X.cols(); ++i)
    Y.col(i) = rec.motion->propagate(X.col(i).head<3>(), X.col(i).tail(2), 1.0);
  estimators::unwrapAngleRows(1u << 2, &Y);
  Eigen::VectorXd y_bar;
  Eigen::MatrixXd Pyy, Pyx;
  estimators::regressionMoments(X, Y, w, &y_bar, &Pyy, &Pyx);
  const Eigen::MatrixXd A = Pxx.ldlt().solve(Pyx.transpose()).transpose();
  small.propagate(o, Q, 1.0);
  const Eigen::Matrix3d Phi_small = small.jacobianLog().back().Phi_R;
  EXPECT_LT((A.leftCols(3) - Phi_small).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(A.middleCols(3, n - 3).cwiseAbs().maxCoeff(), 1e-9);  // A_2 = 0
}

TEST(OcUkf, ConstrainedRegressionAnnihilatesU) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::Matrix<double, 5, 5> B;
    for (int i = 0; i < 25; ++i) B(i) = g(rng);
    const Eigen::Matrix<double, 5, 5> Pxx =
        B * B.transpose() + 0.1 * Eigen::Matrix<double, 5, 5>::Identity();
    Eigen::Matrix<double, Eigen::Dynamic, 5, 0, 2, 5> Pzx(2, 5);
    for (int i = 0; i < 10; ++i) Pzx(i) = g(rng);
    Eigen::Matrix<double, 5, 3> U;
    for (int i = 0; i < 15; ++i) U(i) = g(rng);
    const auto A1 = estimators::constrainedRegression(Pzx, Pxx, U);
    EXPECT_LT((A1 * U).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + A1.cwiseAbs().maxCoeff()));
    // A1 = 0 would pass the line above: A1 is not zero, and not the unconstrained regression
    // (39) either, which does not annihilate a random U.
    EXPECT_GT(A1.cwiseAbs().maxCoeff(), 1e-6);
    const Eigen::Matrix<double, 2, 5> A_free = Pzx * Pxx.inverse();
    EXPECT_GT((A1 - A_free).cwiseAbs().maxCoeff(), 1e-6);
    // With U orthogonal to the measured directions (the rows of A_free) the constraint is
    // inactive and A1 is the unconstrained regression.
    const Eigen::Matrix<double, 5, 3> U_free =
        Eigen::FullPivLU<Eigen::Matrix<double, 2, 5>>(A_free).kernel();
    const auto A1_free = estimators::constrainedRegression(Pzx, Pxx, U_free);
    EXPECT_LT((A1_free - A_free).cwiseAbs().maxCoeff(),
              1e-9 * (1.0 + A_free.cwiseAbs().maxCoeff()));
  }
}

sim::CircleScenario shortCircle(int loops) {
  sim::CircleScenario sc;
  sc.loops = loops;
  return sc;
}

// Section V-B: the observability matrix (54) from each estimator's own Jacobians.
TEST(Observability, NullspaceDimensionOfEveryEstimator) {
  const core::Recording rec = sim::simulate(shortCircle(2), 3);
  const std::map<std::string, int> expected = {{"ideal-ekf", 3}, {"fej-ekf", 3}, {"oc-ekf", 3},
                                               {"oc-ukf", 3},    {"std-ekf", 2}, {"std-ukf", 0}};
  for (const auto& [name, dim] : expected) {
    EstimatorOptions opt;
    opt.log_jacobians = true;
    auto est = registry::makeEstimator(name, opt);
    replay::replay(rec, *est);
    const Eigen::MatrixXd M =
        eval::observabilityMatrix(est->jacobianLog(), est->state().landmarkCount());
    const eval::NullspaceAnalysis a = eval::analyzeNullspace(M);
    const auto& s = a.singular_values;
    EXPECT_EQ(a.dimension, dim) << name << ": smallest singular values (relative) "
                                << (s.tail(4) / s(0)).transpose();
  }
}

}  // namespace
}  // namespace ocslam
