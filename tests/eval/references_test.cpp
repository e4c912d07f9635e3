// References the estimators are scored against: GPS interpolation and gaps, MAP trajectories,
// and the Table III / IV style replays of the real datasets on excerpts cut at run time.
// This file holds the unit-tier cases (tests/README.md); the topic's other tiers are in
// references_app_dataset_test.cpp.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "ocslam/eval/reference.h"
#include "ocslam/eval/truth_metrics.h"
#include "ocslam/models/range_bearing_model.h"
#include "ocslam/models/unicycle_model.h"
#include "test_support.h"
namespace ocslam {
namespace {

core::Recording stepsAt(const std::vector<double>& times) {
  core::Recording rec;
  rec.motion = std::make_shared<models::UnicycleModel>();
  rec.measurement = std::make_shared<models::RangeBearingModel>();
  for (double t : times) {
    core::Step s;
    s.t = t;
    rec.steps.push_back(s);
  }
  return rec;
}

TEST(GpsReference, InterpolatesBetweenCloseFixesAndSkipsGaps) {
  const core::Recording rec = stepsAt({0.0, 0.05, 0.15, 1.0, 3.02, 5.0});
  const std::vector<core::PositionFix> fixes = {
      {0.0, 0, 0}, {0.2, 2, 4}, {2.9, 10, 10}, {3.1, 12, 10}, {4.0, 20, 20}};
  const eval::Reference r = eval::gpsReference(rec, fixes, 0.1, 0.5);
  EXPECT_FALSE(r.has_heading);
  ASSERT_EQ(r.valid.size(), 6u);
  EXPECT_TRUE(r.validAt(0));  // exact fix
  EXPECT_TRUE(r.validAt(1));  // 0.05 s after a fix, fixes 0.2 s apart
  EXPECT_NEAR(r.poses[1](0), 0.5, 1e-12);
  EXPECT_NEAR(r.poses[1](1), 1.0, 1e-12);
  EXPECT_TRUE(r.validAt(2));  // 0.05 s before the fix at 0.2
  EXPECT_NEAR(r.poses[2](0), 1.5, 1e-12);
  EXPECT_FALSE(r.validAt(3));  // inside a 2.7 s gap
  EXPECT_TRUE(r.validAt(4));   // 0.08 s before a fix, fixes 0.2 s apart
  EXPECT_NEAR(r.poses[4](0), 11.2, 1e-12);
  EXPECT_FALSE(r.validAt(5));  // after the last fix
  EXPECT_EQ(r.validCount(), 4u);
}

TEST(ReferenceScorer, ScoresOnlyStepsWithAReferenceAndOnlyTheChosenLandmarks) {
  const core::Recording rec = stepsAt({0, 1, 2});
  eval::Reference ref;
  ref.kind = "map";
  ref.poses = {core::Pose2(0, 0, 0), core::Pose2(1, 0, 0), core::Pose2(2, 0, 0)};
  ref.valid = {1, 0, 1};
  ref.landmarks = {{7, Eigen::Vector2d(1, 1)}, {8, Eigen::Vector2d(5, 5)}};
  ref.scored_landmarks = {7};
  eval::ReferenceScorer scorer(ref);
  estimators::SlamState s(core::Pose2(0.3, 0.4, 0.0), Eigen::Matrix3d::Identity());
  s.addLandmark(7, Eigen::Vector2d(1, 2), Eigen::MatrixXd::Zero(2, 3), Eigen::Matrix2d::Identity());
  s.addLandmark(8, Eigen::Vector2d(0, 0), Eigen::MatrixXd::Zero(2, 5), Eigen::Matrix2d::Identity());
  for (int k = 0; k < 3; ++k) scorer.score(k, s);
  const eval::ErrorSummary e = eval::summarizeRun(scorer.errors());
  EXPECT_EQ(e.scored_steps, 2u);
  // Steps 0 and 2: squared position errors 0.25 and (1.7^2 + 0.4^2) = 3.05.
  EXPECT_NEAR(e.robot_position_rmse_m, std::sqrt((0.25 + 3.05) / 2), 1e-12);
  // Landmark 7 only (error 1 m), not landmark 8 (error 7 m).
  EXPECT_NEAR(e.landmark_position_rmse_m, 1.0, 1e-12);
}

TEST(ReferenceScorer, PredictedSigmasAreTheRootMeanOfTheOwnVariancesLikeTheRmse) {
  eval::Reference ref;
  ref.kind = "truth";
  ref.poses = {core::Pose2(0, 0, 0), core::Pose2(1, 0, 0), core::Pose2(2, 0, 0)};
  ref.valid = {1, 0, 1};
  const auto state = [](double pxx, double pyy, double pphi) {
    return estimators::SlamState(core::Pose2(0, 0, 0),
                                 Eigen::Vector3d(pxx, pyy, pphi).asDiagonal().toDenseMatrix());
  };
  // Position variances trace(P_xy) = 4 at both scored steps, heading variances 0.01 and 0.04;
  // the unscored step 1 must not count.
  const estimators::SlamState s0 = state(1, 3, 0.01), s1 = state(100, 100, 1),
                              s2 = state(2, 2, 0.04);
  eval::ReferenceScorer a(ref);
  a.score(0, s0);
  a.score(1, s1);
  a.score(2, s2);
  const eval::ErrorSummary e = eval::summarizeRun(a.errors());
  EXPECT_NEAR(e.robot_position_sigma_m, 2.0, 1e-12);
  EXPECT_NEAR(e.robot_heading_sigma_rad, std::sqrt(0.025), 1e-12);  // not (0.1 + 0.2) / 2

  // Over runs: per step the root of the mean variance over runs, then the mean over steps,
  // as the Monte-Carlo RMSE. Run d has heading variances 0.09 and 0.04 (and its own step 1).
  ref.valid = {1, 1, 1};
  eval::ReferenceScorer c(ref), d(ref);
  for (auto* scorer : {&c, &d}) {
    scorer->score(0, scorer == &c ? s0 : state(1, 3, 0.09));
    scorer->score(1, scorer == &c ? s0 : state(1, 3, 0.01));
    scorer->score(2, s2);
  }
  eval::MonteCarloAccumulator acc;
  acc.add(c.errors());
  acc.add(d.errors());
  const eval::ErrorSummary m = acc.summary();
  EXPECT_NEAR(m.robot_position_sigma_m, 2.0, 1e-12);
  EXPECT_NEAR(m.robot_heading_sigma_rad, (std::sqrt(0.05) + 0.1 + 0.2) / 3, 1e-12);
}
}  // namespace

}  // namespace ocslam
