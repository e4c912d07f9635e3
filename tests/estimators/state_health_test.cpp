// Numerical health (docs/reliability.md): the state checks find each kind of broken covariance,
// and a Cholesky failure in sigma-point generation is absorbed by jitter, counted, never a crash.

#include "ocslam/estimators/state_health.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <limits>

#include "ocslam/estimators/unscented_transform.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/replay/evaluation.h"
#include "ocslam/sim/simulator.h"

namespace ocslam {
namespace {

using estimators::checkStateHealth;
using estimators::SlamState;

SlamState healthyState() {
  SlamState s(core::Pose2(1.0, 2.0, 0.3), Eigen::Vector3d(0.04, 0.09, 0.01).asDiagonal());
  Eigen::Matrix<double, 2, 3> A;
  A << 1.0, 0.0, -0.5, 0.0, 1.0, 0.8;
  s.addLandmarkFromRobot(7, Eigen::Vector2d(3.0, 4.0), A, Eigen::Vector2d(0.2, 0.3).asDiagonal());
  return s;
}

TEST(StateHealth, AHealthyStatePassesBothLevels) {
  const SlamState s = healthyState();
  EXPECT_FALSE(checkStateHealth(s, false).has_value());
  EXPECT_FALSE(checkStateHealth(s, true).has_value());
}

TEST(StateHealth, CheapChecksCatchABrokenRobotBlock) {
  SlamState s = healthyState();
  s.mean()(2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(checkStateHealth(s, false).value_or(""), "robot estimate is not finite");

  s = healthyState();
  s.cov()(0, 0) = -1e-3;
  EXPECT_EQ(checkStateHealth(s, false).value_or(""), "negative robot variance");

  s = healthyState();  // variances fine, correlation above 1: indefinite
  s.cov()(0, 1) = s.cov()(1, 0) = 0.5;
  EXPECT_EQ(checkStateHealth(s, false).value_or(""),
            "robot covariance is not positive semi-definite");
}

TEST(StateHealth, FullCheckCatchesTheLandmarkBlock) {
  SlamState s = healthyState();
  const int l = SlamState::index(0);
  s.cov()(l, l + 1) = s.cov()(l + 1, l) = 5.0;  // |rho| > 1 between the landmark's x and y
  EXPECT_FALSE(checkStateHealth(s, false).has_value()) << "the cheap level sees only the robot";
  EXPECT_NE(checkStateHealth(s, true).value_or("").find("not positive semi-definite"),
            std::string::npos);

  s = healthyState();
  s.cov()(l, 0) += 1e-3;  // one triangle only
  EXPECT_EQ(checkStateHealth(s, true).value_or(""), "covariance is not symmetric");

  s = healthyState();
  s.cov()(l + 1, l + 1) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(checkStateHealth(s, true).value_or(""), "covariance is not finite");
}

TEST(CholeskyWithJitter, RankDeficientMatrixNeedsJitterAndIsReproduced) {
  Eigen::Matrix<double, 5, 1> v;
  v << 1.0, -2.0, 0.5, 3.0, 1.5;
  const Eigen::Matrix<double, 5, 5> C = v * v.transpose();  // rank 1: LLT fails
  using Llt5 = Eigen::LLT<Eigen::Matrix<double, 5, 5>>;
  ASSERT_NE(Llt5(C).info(), Eigen::Success);
  Eigen::Matrix<double, 5, 5> L;
  const int retries = estimators::choleskyWithJitter(C, &L);
  EXPECT_GE(retries, 1);
  EXPECT_LE(retries, 30);
  EXPECT_TRUE(L.allFinite());
  EXPECT_LT((L * L.transpose() - C).cwiseAbs().maxCoeff(), 1e-6 * C.diagonal().mean());
}

TEST(CholeskyWithJitter, IndefiniteMatrixFallsBackToTheDiagonal) {
  Eigen::Matrix3d C;
  // Eigenvalue -1e20 against unit variances: jitter stops at 1e17 x the mean diagonal.
  C << 1.0, 1e20, 0.0, 1e20, 1.0, 0.0, 0.0, 0.0, 1.0;
  Eigen::Matrix3d L;
  EXPECT_EQ(estimators::choleskyWithJitter(C, &L), 31);
  EXPECT_TRUE(L.allFinite());
  EXPECT_TRUE(L.isDiagonal());
}

// A START prior of exactly zero makes the first sigma-point factorisation fail in every
// UKF: the run must go on, count the jitter, and stay healthy.
TEST(CholeskyWithJitter, UkfsSurviveAZeroStartCovariance) {
  sim::CircleScenario sc;
  sc.loops = 1;
  core::Recording rec = sim::simulate(sc, 4);
  rec.start_cov.setZero();
  for (const registry::EstimatorDescriptor& d : registry::estimatorDescriptors()) {
    if (!d.uses_sigma_points) continue;
    const std::string& name = d.name;
    const replay::EstimatorRun run = replay::runAndScore(rec, name, {});
    EXPECT_GT(run.result.counters.cholesky_jitters, 0) << name;
    EXPECT_EQ(run.failure_step, -1) << name << ": " << run.failure_reason;
    EXPECT_TRUE(run.result.trajectory.back().x.allFinite()) << name;
  }
}

}  // namespace
}  // namespace ocslam
