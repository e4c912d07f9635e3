// One invariant suite, run against every estimator (as manif runs one suite against every
// group): finite, symmetric, positive semi-definite covariance at every step; zero-noise
// recordings reproduce the truth; repeated runs are bit-identical; and a short Monte-Carlo
// study reproduces the paper's consistency ranking.
// This file holds the unit-tier cases (tests/README.md); the topic's other tiers are in
// estimator_invariants_soak_test.cpp.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstring>

#include "estimator_invariants_fixtures.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/replay/evaluation.h"
#include "ocslam/replay/monte_carlo.h"
#include "ocslam/sim/simulator.h"
namespace ocslam {
namespace {

INSTANTIATE_TEST_SUITE_P(Invariants, EveryEstimator,
                         ::testing::ValuesIn(registry::estimatorNames()), [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (c == '-' || c == '.') c = '_';
                           return n;
                         });

TEST_P(EveryEstimator, CovarianceStaysFiniteSymmetricPositiveSemidefinite) {
  sim::CircleScenario sc;
  sc.loops = 2;
  const core::Recording rec = sim::simulate(sc, 11);
  auto est = registry::makeEstimator(GetParam(), {});
  int bad_steps = 0;
  replay::replay(rec, *est, [&](int k, const estimators::SlamState& s) {
    const Eigen::MatrixXd P = s.cov();
    const bool finite = s.mean().allFinite() && P.allFinite();
    const double scale = P.diagonal().cwiseAbs().maxCoeff();
    const double asym = (P - P.transpose()).cwiseAbs().maxCoeff();
    const double min_eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(P).eigenvalues()(0);
    if (!finite || asym > 1e-12 * scale || min_eig < -1e-9 * scale) {
      if (bad_steps++ < 3)
        ADD_FAILURE() << GetParam() << " step " << k << ": finite " << finite << ", asymmetry "
                      << asym << ", smallest eigenvalue " << min_eig << " (scale " << scale << ")";
    }
  });
  EXPECT_EQ(bad_steps, 0);
  EXPECT_EQ(est->state().landmarkCount(), static_cast<int>(rec.landmarkCount()));
}

TEST_P(EveryEstimator, ZeroNoiseRecordingReproducesTheTruth) {
  sim::CircleScenario sc;
  sc.loops = 1;
  sc.noise = false;
  // Small stated sigmas: the UKFs' sigma-point means differ from f(x) by O(P), so the truth is
  // reproduced to the order of the covariance, the EKFs' exactly.
  sc.wheel_noise_fraction = 1e-5;
  sc.range_noise_fraction = 1e-5;
  sc.bearing_noise = 1e-5;
  sc.start_sigma_xy = 1e-6;
  sc.start_sigma_phi = 1e-7;
  const core::Recording rec = sim::simulate(sc, 5);
  const replay::EstimatorRun run = replay::runAndScore(rec, GetParam(), {});
  const bool ekf = GetParam().find("ekf") != std::string::npos;
  const double tol = ekf ? 1e-9 : 1e-6;
  double worst = 0;
  for (std::size_t k = 0; k < rec.steps.size(); ++k)
    worst = std::max(worst, std::sqrt(run.errors.position_sq[k] + run.errors.heading_sq[k]));
  EXPECT_LT(worst, tol) << GetParam();
  for (const auto& [id, m] : run.result.final_map)
    EXPECT_LT((m.p - rec.truth_landmarks.at(id)).norm(), tol) << GetParam() << " landmark " << id;
}

TEST_P(EveryEstimator, RepeatedRunsAreBitIdentical) {
  sim::CircleScenario sc;
  sc.loops = 1;
  const core::Recording rec = sim::simulate(sc, 2);
  const replay::EstimatorRun a = replay::runAndScore(rec, GetParam(), {});
  const replay::EstimatorRun b = replay::runAndScore(rec, GetParam(), {});
  ASSERT_EQ(a.result.trajectory.size(), b.result.trajectory.size());
  for (std::size_t k = 0; k < a.result.trajectory.size(); ++k) {
    ASSERT_EQ(std::memcmp(a.result.trajectory[k].x.data(), b.result.trajectory[k].x.data(),
                          3 * sizeof(double)),
              0)
        << "step " << k;
    ASSERT_EQ(std::memcmp(a.result.trajectory[k].P.data(), b.result.trajectory[k].P.data(),
                          9 * sizeof(double)),
              0)
        << "step " << k;
  }
}

TEST(MonteCarlo, ResultsDoNotDependOnTheThreadCount) {
  sim::CircleScenario sc;
  sc.loops = 1;
  auto simulate_run = [sc](std::uint64_t s) { return sim::simulate(sc, s); };
  replay::MonteCarloOptions o;
  o.runs = 4;
  o.seed = 9;
  const std::vector<std::string> names = {"std-ekf", "oc-ukf"};
  o.threads = 1;
  const auto one = replay::runMonteCarlo(simulate_run, names, o);
  o.threads = 3;
  const auto three = replay::runMonteCarlo(simulate_run, names, o);
  for (std::size_t e = 0; e < names.size(); ++e) {
    const auto a = one.estimators[e].accumulator.summary();
    const auto b = three.estimators[e].accumulator.summary();
    EXPECT_EQ(a.robot_position_rmse_m, b.robot_position_rmse_m);
    EXPECT_EQ(a.robot_pose_nees, b.robot_pose_nees);
    EXPECT_EQ(a.landmark_position_nees, b.landmark_position_nees);
    EXPECT_EQ(one.estimators[e].accumulator.poseNees(), three.estimators[e].accumulator.poseNees());
  }
}

// Table I's consistency ranking on a short study: the estimators with the right
// unobservable subspace (Ideal-EKF, OC-UKF, OC-EKF) are more consistent than the standard ones.
TEST(MonteCarlo, ShortStudyReproducesThePapersNeesRanking) {
  sim::CircleScenario sc;
  sc.loops = 4;
  auto simulate_run = [sc](std::uint64_t s) { return sim::simulate(sc, s); };
  replay::MonteCarloOptions o;
  o.runs = 6;
  o.seed = 1;
  o.threads = 2;
  const std::vector<std::string> names = {"ideal-ekf", "oc-ukf", "oc-ekf", "std-ukf", "std-ekf"};
  const auto mc = replay::runMonteCarlo(simulate_run, names, o);
  std::map<std::string, eval::ErrorSummary> s;
  for (const auto& e : mc.estimators) s[e.name] = e.accumulator.summary();
  for (const char* good : {"ideal-ekf", "oc-ukf", "oc-ekf"})
    for (const char* bad : {"std-ukf", "std-ekf"}) {
      EXPECT_LT(s[good].robot_pose_nees, s[bad].robot_pose_nees) << good << " vs " << bad;
      EXPECT_LT(s[good].landmark_position_nees, s[bad].landmark_position_nees)
          << good << " vs " << bad;
    }
}
}  // namespace

}  // namespace ocslam
