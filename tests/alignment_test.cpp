// Alignment before scoring (eval/alignment.h, docs/outputs.md): the fits recover known motions,
// and a reference moved by any rigid motion scores the same once aligned.

#include "ocslam/eval/alignment.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "ocslam/eval/reference_error.h"
#include "ocslam/replay/evaluation.h"
#include "ocslam/sim/simulator.h"

namespace ocslam {
namespace {

TEST(Alignment, Se2FitRecoversAKnownMotionAndFirstPoseMapsThePose) {
  eval::Se2Transform truth;
  truth.theta = 0.7;
  truth.t = Eigen::Vector2d(3.0, -2.0);
  std::vector<Eigen::Vector2d> est, ref;
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector2d p(std::cos(0.3 * i) * i, std::sin(0.5 * i));
    est.push_back(p);
    ref.push_back(truth.apply(p));
  }
  const eval::Se2Transform fit = eval::fitSe2(est, ref);
  EXPECT_NEAR(fit.theta, 0.7, 1e-12);
  EXPECT_NEAR((fit.t - truth.t).norm(), 0.0, 1e-12);
  const eval::Se2Transform back = fit.inverse();
  EXPECT_NEAR((back.apply(fit.apply(est[5])) - est[5]).norm(), 0.0, 1e-12);
  // Too few points: the identity.
  EXPECT_EQ(eval::fitSe2({est[0]}, {ref[0]}).theta, 0.0);

  const core::Pose2 a(1.0, 2.0, 0.3), b(-4.0, 0.5, -2.9);
  const core::Pose2 mapped = eval::fitFirstPose(a, b).apply(a);
  EXPECT_NEAR((mapped - b).norm(), 0.0, 1e-12);
  EXPECT_THROW(eval::parseAlignmentMode("sim3"), std::invalid_argument);
  EXPECT_EQ(eval::parseAlignmentMode("first-pose"), eval::AlignmentMode::kFirstPose);
}

TEST(Alignment, AReferenceInAnotherFrameScoresTheSameOnceAligned) {
  sim::IndoorScenario sc;
  sc.loops = 1;
  const core::Recording rec = sim::simulate(sc, 11);
  const eval::Reference truth = eval::truthReference(rec);
  eval::Se2Transform motion;
  motion.theta = 0.25;  // 14 degrees, as a MAP whose heading was fixed by dead reckoning
  motion.t = Eigen::Vector2d(1.5, -0.5);
  const eval::Reference rotated = eval::transformed(truth, motion);
  for (const char* name : {"oc-ukf", "std-ekf"}) {
    SCOPED_TRACE(name);
    const auto plain = replay::runAndScore(rec, name, {}, &rotated);
    const auto aligned =
        replay::runAndScore(rec, name, {}, &rotated, -1, nullptr, eval::AlignmentMode::kSe2);
    const auto aligned_truth =
        replay::runAndScore(rec, name, {}, &truth, -1, nullptr, eval::AlignmentMode::kSe2);
    const auto& e = aligned.report.errors;
    EXPECT_GT(plain.report.errors.robot_position_rmse_m, 5 * e.robot_position_rmse_m);
    EXPECT_NEAR(e.robot_position_rmse_m, aligned_truth.report.errors.robot_position_rmse_m, 1e-9);
    EXPECT_NEAR(e.robot_pose_nees / aligned_truth.report.errors.robot_pose_nees, 1.0, 1e-9);
    EXPECT_NEAR(e.landmark_position_rmse_m, aligned_truth.report.errors.landmark_position_rmse_m,
                1e-9);
    EXPECT_EQ(aligned.report.alignment, "se2");
    // The fitted motion is the one applied, up to the estimate's own small frame error.
    EXPECT_NEAR(aligned.report.alignment_transform.theta,
                motion.theta + aligned_truth.report.alignment_transform.theta, 1e-9);
    // first-pose: the first scored pose coincides, so its error vanishes.
    const auto first =
        replay::runAndScore(rec, name, {}, &rotated, -1, nullptr, eval::AlignmentMode::kFirstPose);
    EXPECT_LT(first.errors.position_sq.front(), 1e-18);
  }
}

// The reference's own error (eval/reference_error.h): zero for the truth itself; for the truth
// in another frame, the frame error without alignment and none after it.
TEST(Alignment, TheReferencesOwnErrorAgainstTruthWithAndWithoutAlignment) {
  sim::IndoorScenario sc;
  sc.loops = 1;
  const core::Recording rec = sim::simulate(sc, 3);
  const eval::ReferenceTruthError zero =
      eval::referenceTruthError(rec, rec.truth, rec.truth_landmarks);
  EXPECT_EQ(zero.poses, static_cast<int>(rec.truth.size()));
  EXPECT_EQ(zero.landmarks, static_cast<int>(rec.truth_landmarks.size()));
  EXPECT_LT(zero.position_rmse_m + zero.heading_rmse_rad + zero.landmark_rmse_m, 1e-12);
  eval::Se2Transform motion;
  motion.theta = -0.24;
  motion.t = Eigen::Vector2d(0.3, 2.0);
  std::vector<core::Pose2> poses;
  for (const core::Pose2& p : rec.truth) poses.push_back(motion.apply(p));
  std::map<int, Eigen::Vector2d> lms;
  for (const auto& [id, p] : rec.truth_landmarks) lms[id] = motion.apply(p);
  const eval::ReferenceTruthError e = eval::referenceTruthError(rec, poses, lms);
  EXPECT_NEAR(e.heading_rmse_rad, 0.24, 1e-12);
  EXPECT_GT(e.position_rmse_m, 1.0);
  EXPECT_GT(e.landmark_rmse_m, 1.0);
  EXPECT_NEAR(e.alignment.theta, 0.24, 1e-12);
  EXPECT_LT(e.aligned_position_rmse_m + e.aligned_heading_rmse_rad + e.aligned_landmark_rmse_m,
            1e-9);
  core::Recording no_truth = rec;
  no_truth.truth.clear();
  EXPECT_THROW(eval::referenceTruthError(no_truth, poses, lms), std::invalid_argument);
}

}  // namespace
}  // namespace ocslam
