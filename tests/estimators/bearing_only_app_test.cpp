// Bearing-only SLAM (Section VII-B, Table II): the bearing-only model's Jacobians, the delayed
// initialiser's triangulation and parallax rule, and every estimator on bearing-only
// recordings of the Table II scenario (finite PSD covariance, zero-noise truth, the OC
// variants' 3-dim nullspace, a short Monte-Carlo consistency ranking), and its low-noise
// variant (the turn rate's own noise, in the simulator and in every filter's Q).
// This file holds the app-tier cases (tests/README.md); the topic's other tiers are in
// bearing_only_test.cpp.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <nlohmann/json.hpp>

#include "bearing_only_fixtures.h"
#include "linearization_points.h"
#include "ocslam/app/montecarlo_command.h"
#include "ocslam/core/angles.h"
#include "ocslam/estimators/constant_size_ukf.h"
#include "ocslam/estimators/delayed_initializer.h"
#include "ocslam/estimators/ekf.h"
#include "ocslam/eval/observability.h"
#include "ocslam/models/range_bearing_model.h"
#include "ocslam/models/unicycle_model.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/replay/evaluation.h"
#include "ocslam/replay/monte_carlo.h"
#include "ocslam/replay/replay_engine.h"
#include "ocslam/sim/simulator.h"
#include "test_support.h"
namespace ocslam {
namespace {

// The app runs the variant, and its JSON carries each filter's own predicted sigmas: every
// filter is consistent on it, so they are close to the measured RMSEs.
TEST(BearingOnlyMonteCarlo, AppRunsTheTable2LowNoiseScenarioWithPredictedSigmas) {
  testing::TempDir dir;
  const auto r = testing::run(testing::appPath("ocslam-montecarlo") +
                              " -q --scenario table2-low-noise --loops 1 --runs 3 --seed 3 "
                              "--threads 1 --json " +
                              (dir / "low.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("turn-rate noise 1% of w"), std::string::npos) << r.output;
  const auto j = nlohmann::json::parse(testing::readFile(dir / "low.json"));
  EXPECT_EQ(j["scenario"], "table2-low-noise");
  ASSERT_EQ(j["filters"].size(), bearingOnlyEstimators().size());
  for (const auto& f : j["filters"]) {
    const double pos = f["robot_position_sigma_m"], head = f["robot_heading_sigma_rad"];
    EXPECT_GT(f["robot_position_rmse_m"].get<double>() / pos, 0.5) << f["name"];
    EXPECT_LT(f["robot_position_rmse_m"].get<double>() / pos, 2.0) << f["name"];
    EXPECT_GT(f["robot_heading_rmse_rad"].get<double>() / head, 0.5) << f["name"];
    EXPECT_LT(f["robot_heading_rmse_rad"].get<double>() / head, 2.0) << f["name"];
    EXPECT_EQ(f["mean_without_diverged"]["robot_position_sigma_m"], pos) << f["name"];
    for (const auto& run : f["per_run"])
      EXPECT_GT(run["robot_heading_sigma_rad"].get<double>(), 0.0) << f["name"];
  }
}

// The app runs the study: every estimator, all landmarks scored, results in JSON.
TEST(BearingOnlyMonteCarlo, AppRunsTheTable2Scenario) {
  testing::TempDir dir;
  const auto r = testing::run(testing::appPath("ocslam-montecarlo") +
                              " -q --scenario table2 --loops 1 --runs 2 --seed 3 --threads 1 "
                              "--json " +
                              (dir / "t2.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("Bearing-only SLAM (Table II scenario)"), std::string::npos);
  const auto j = nlohmann::json::parse(testing::readFile(dir / "t2.json"));
  EXPECT_EQ(j["scenario"], "table2");
  EXPECT_EQ(j["poses"], 127);                                      // round(2 pi / 0.05) + 1
  ASSERT_EQ(j["filters"].size(), bearingOnlyEstimators().size());  // "all"
  for (const auto& f : j["filters"]) {
    EXPECT_EQ(f["failed_runs"], 0) << f["name"];
    EXPECT_TRUE(std::isfinite(f["robot_pose_nees"].get<double>())) << f["name"];
    EXPECT_GT(f["landmark_position_nees"].get<double>(), 0.0) << f["name"];
  }
  const auto bad = testing::run(testing::appPath("ocslam-montecarlo") + " --scenario table3");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("table2"), std::string::npos);
}
}  // namespace

}  // namespace ocslam
