// Batch MAP (lib/ocslam/batch): exact recovery on noise-free recordings for every motion model,
// marginal covariances against linear propagation, the simulated indoor square against truth
// and the OC-EKF, the real Victoria Park graph (both linear solvers), the reference file
// (round trip, malformed files) and the ocslam-map app.
// This file holds the dataset-tier cases (tests/README.md); the topic's other tiers are in
// map_app_test.cpp, map_test.cpp.

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "map_fixtures.h"
#include "ocslam/batch/map_problem.h"
#include "ocslam/core/angles.h"
#include "ocslam/core/input_error.h"
#include "ocslam/io/corner_log.h"
#include "ocslam/io/map_reference.h"
#include "ocslam/io/victoria_park_isam.h"
#include "ocslam/models/ackermann_model.h"
#include "ocslam/models/range_bearing_model.h"
#include "ocslam/models/relative_pose_model.h"
#include "ocslam/models/unicycle_model.h"
#include "ocslam/output/map_reference_writer.h"
#include "ocslam/replay/map_initial_guess.h"
#include "ocslam/sim/simulator.h"
#include "test_support.h"
namespace ocslam {
namespace {

// ---------------------------------------------------------------------------------------------
// The real Victoria Park graph, first 500 poses.

TEST(MapVictoriaPark, First500PosesConvergeAndBothSolversAgree) {
  const std::string path = testing::datasetsDir() + "/victoria_park_isam/victoria_park.txt";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent";
  io::VictoriaGraphOptions vo;
  vo.max_poses = 500;
  const core::Recording rec = io::loadVictoriaParkGraph(path, vo);
  ASSERT_EQ(rec.steps.size(), 500u);

  batch::MapOptions o;
  const batch::MapResult chol = replay::solveMapFromGuesses(rec, o);
  o.solver = batch::LinearSolver::kSparseSchur;
  const batch::MapResult schur = replay::solveMapFromGuesses(rec, o);
  for (const batch::MapResult* r : {&chol, &schur}) {
    ASSERT_TRUE(r->summary.usable) << r->summary.full_report;
    EXPECT_TRUE(r->summary.converged) << r->summary.brief_report;
    EXPECT_TRUE(r->summary.first_pose_fixed);
    EXPECT_EQ(r->summary.stages.size(), 1u);  // full-rank odometry: no continuation
    EXPECT_EQ(r->summary.residuals, 499 * 3 + r->summary.measurement_factors * 2);
    EXPECT_EQ(r->summary.free_variables, 499 * 3 + 2 * static_cast<int>(r->landmarks.size()));
    EXPECT_GT(r->summary.normalizedChi2(), 0.5);
    EXPECT_LT(r->summary.normalizedChi2(), 1.5);
    EXPECT_LT(r->summary.iterations, 50);
  }
  EXPECT_EQ(chol.summary.solver, "sparse-normal-cholesky");
  EXPECT_EQ(schur.summary.solver, "sparse-schur");
  EXPECT_NEAR(chol.summary.final_cost, schur.summary.final_cost, 1e-6 * chol.summary.final_cost);
  ASSERT_EQ(chol.poses.size(), schur.poses.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < chol.poses.size(); ++k) {
    worst = std::max(worst, (chol.poses[k].x.head<2>() - schur.poses[k].x.head<2>()).norm());
    worst = std::max(worst, std::abs(core::wrapAngle(chol.poses[k].x(2) - schur.poses[k].x(2))));
  }
  for (const auto& [id, p] : chol.landmarks)
    worst = std::max(worst, (p - schur.landmarks.at(id)).norm());
  EXPECT_LT(worst, 1e-6);
}
}  // namespace

}  // namespace ocslam
