// Scoring paths of the replay, at library level with hand-computed expectations: a GPS file
// as the reference (io::loadPositionFixes, eval::gpsReference), the choice of scored landmarks
// of a MAP reference (eval::trajectoryReference), and runs that fail the state health checks
// (counted in failed_runs, left out of the Monte-Carlo averages and of the partial results).
// This file holds the dataset-tier cases (tests/README.md); the topic's other tiers are in
// replay_scoring_app_test.cpp, replay_scoring_test.cpp.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <tuple>

#include "ocslam/core/angles.h"
#include "ocslam/core/input_error.h"
#include "ocslam/core/se2.h"
#include "ocslam/eval/alignment.h"
#include "ocslam/eval/reference.h"
#include "ocslam/io/mrclam.h"
#include "ocslam/io/position_fixes.h"
#include "ocslam/models/range_bearing_model.h"
#include "ocslam/models/unicycle_model.h"
#include "ocslam/output/monte_carlo_partial.h"
#include "ocslam/output/replay_files.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/replay/evaluation.h"
#include "ocslam/replay/monte_carlo.h"
#include "ocslam/sim/simulator.h"
#include "test_recordings.h"
#include "test_support.h"
namespace ocslam {
namespace {

// The FEJ-EKF and the OC-EKF diverge on MRCLAM robot 1 (docs/estimators.md, "FEJ and OC-EKF on
// MRCLAM"): the health checks catch it, the run is reported with its step and reason and left
// unscored, and the other estimators keep their scores.
TEST(FailedRuns, FejAndOcEkfOnMrclam7AreCaughtAndReportedNotAveraged) {
  if (!testing::datasetAvailable("mrclam7")) GTEST_SKIP() << "mrclam7 is absent";
  io::MrclamOptions opt;
  const core::Recording rec = io::loadMrclam(testing::datasetsDir() + "/mrclam7", opt);
  // The steps docs/estimators.md quotes ("FEJ and OC-EKF on MRCLAM").
  const std::map<std::string, int> expected_step = {{"fej-ekf", 14257}, {"oc-ekf", 17289}};
  for (const char* name : {"fej-ekf", "oc-ekf"}) {
    SCOPED_TRACE(name);
    const replay::EstimatorRun run = replay::runAndScore(rec, name, {});
    ASSERT_TRUE(run.report.run.has_value());
    EXPECT_EQ(run.report.run->failure_step, expected_step.at(name));
    EXPECT_FALSE(run.report.run->failure_reason.empty());
    EXPECT_FALSE(run.report.accuracy.scored);  // no RMSE or NEES is reported for it
  }
  const replay::EstimatorRun ukf = replay::runAndScore(rec, "oc-ukf", {});
  EXPECT_FALSE(ukf.report.run->failed());
  EXPECT_TRUE(ukf.report.accuracy.scored);
  EXPECT_LT(ukf.report.accuracy.errors.robot_position_rmse_m, 1.0);
}

// Issue 14's "every robot 1-5 replayed by every estimator without an abort" (docs/datasets.md,
// "Table III on MRCLAM"), on both MRCLAM folders with KNOWN landmarks as Table III gives them:
// every run ends either healthy with a finite final state, or flagged with its step and reason.
// One case per folder and robot, so that ctest runs them in parallel.
class MrclamEveryEstimator : public ::testing::TestWithParam<std::tuple<const char*, int>> {};

TEST_P(MrclamEveryEstimator, ReplaysWithoutAnAbort) {
  const auto [dataset, robot] = GetParam();
  if (!testing::datasetAvailable(dataset)) GTEST_SKIP() << dataset << " is absent";
  io::MrclamOptions opt;
  opt.robot = robot;
  opt.known_subjects = {6, 9, 16, 19};
  const core::Recording rec = io::loadMrclam(testing::datasetsDir() + "/" + dataset, opt);
  for (const char* name : {"std-ekf", "fej-ekf", "oc-ekf", "std-ukf", "oc-ukf"}) {
    SCOPED_TRACE(name);
    replay::EstimatorRun run;
    ASSERT_NO_THROW(run = replay::runAndScore(rec, name, {}));
    ASSERT_TRUE(run.report.run.has_value());
    const eval::RunOutcome& outcome = *run.report.run;
    if (outcome.failed()) {
      EXPECT_FALSE(outcome.failure_reason.empty());
      EXPECT_FALSE(run.report.accuracy.scored);
      std::printf("%s robot %d %s: failed at step %d (%s)\n", dataset, robot, name,
                  outcome.failure_step, outcome.failure_reason.c_str());
    } else {
      EXPECT_TRUE(outcome.final_pose.allFinite());
      EXPECT_EQ(run.report.accuracy.scored, rec.hasTruth());
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, MrclamEveryEstimator,
                         ::testing::Combine(::testing::Values("mrclam7", "mrclam1"),
                                            ::testing::Range(1, 6)),
                         [](const ::testing::TestParamInfo<std::tuple<const char*, int>>& info) {
                           return std::string(std::get<0>(info.param)) + "_robot" +
                                  std::to_string(std::get<1>(info.param));
                         });
}  // namespace

}  // namespace ocslam
