// Alignment before scoring (eval/alignment.h, docs/outputs.md): the fits recover known motions
// T_ref_est, and a reference moved by any rigid motion scores the same once aligned.

#include "ocslam/eval/alignment.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ocslam/core/se2.h"
#include "ocslam/eval/reference_error.h"
#include "ocslam/replay/evaluation.h"
#include "ocslam/sim/simulator.h"

namespace ocslam {
namespace {

// A fit from exact, noiseless data reproduces its motion to rounding.
constexpr double kExactFitTol = 1e-12;

TEST(Alignment, FirstPoseMapsTheEstimatedPoseOntoTheReferences) {
  // est (1, 2, 0.3), ref (-4, 0.5, -2.9): theta = wrap(-2.9 - 0.3) = -3.2 + 2 pi, and
  // t = p_ref - R(theta) p_est.
  const core::Pose2 est(1.0, 2.0, 0.3), ref(-4.0, 0.5, -2.9);
  const core::Se2d T_ref_est = eval::fitFirstPose(est, ref);
  const double theta = -3.2 + 2.0 * core::kPi;
  EXPECT_NEAR(T_ref_est.theta(), theta, kExactFitTol);
  const double c = std::cos(theta), s = std::sin(theta);
  EXPECT_NEAR(T_ref_est.translation()(0), -4.0 - (c * 1.0 - s * 2.0), kExactFitTol);
  EXPECT_NEAR(T_ref_est.translation()(1), 0.5 - (s * 1.0 + c * 2.0), kExactFitTol);
  const core::Pose2 mapped = T_ref_est * est;
  EXPECT_NEAR((mapped - ref).norm(), 0.0, kExactFitTol);
  EXPECT_THROW(eval::parseAlignmentMode("sim3"), std::invalid_argument);
  EXPECT_EQ(eval::parseAlignmentMode("first-pose"), eval::AlignmentMode::kFirstPose);
}

TEST(Alignment, FitAlignmentUsesOnlyValidStepsAndTransformedMovesEverything) {
  // The reference is the estimate moved by a 90 degree turn and (3, -1), except step 1, which
  // is invalid and far off: the fit ignores it.
  const std::vector<core::Pose2> trajectory = {
      {0.0, 0.0, 0.0}, {1.0, 0.0, 0.1}, {1.0, 1.0, 0.2}, {0.0, 2.0, 0.3}};
  eval::Reference reference;
  reference.poses = {{3.0, -1.0, core::kPi / 2},
                     {50.0, 50.0, 0.0},
                     {2.0, 0.0, 0.2 + core::kPi / 2},
                     {1.0, -1.0, 0.3 + core::kPi / 2}};
  reference.valid = {1, 0, 1, 1};
  const std::optional<core::Se2d> T_ref_est =
      eval::fitAlignment(eval::AlignmentMode::kSe2, trajectory, reference);
  ASSERT_TRUE(T_ref_est);
  EXPECT_NEAR(T_ref_est->theta(), core::kPi / 2, kExactFitTol);
  EXPECT_NEAR((T_ref_est->translation() - Eigen::Vector2d(3.0, -1.0)).norm(), 0.0, kExactFitTol);
  // first-pose: the first valid step (0) alone.
  const std::optional<core::Se2d> first =
      eval::fitAlignment(eval::AlignmentMode::kFirstPose, trajectory, reference);
  ASSERT_TRUE(first);
  EXPECT_NEAR(first->theta(), core::kPi / 2, kExactFitTol);
  EXPECT_FALSE(eval::fitAlignment(eval::AlignmentMode::kNone, trajectory, reference));

  // The reference moved into the estimate's frame (T_est_ref = T_ref_est^-1) is the estimate at
  // the valid steps; its landmarks move with it: (3, 1) in the reference is (2, 0) in the
  // estimate's frame.
  reference.landmarks[7] = Eigen::Vector2d(3.0, 1.0);
  const eval::Reference in_est = eval::transformed(reference, T_ref_est->inverse());
  for (std::size_t k : {0, 2, 3})
    EXPECT_NEAR((in_est.poses[k] - trajectory[k]).norm(), 0.0, kExactFitTol) << k;
  EXPECT_NEAR((in_est.landmarks.at(7) - Eigen::Vector2d(2.0, 0.0)).norm(), 0.0, kExactFitTol);
}

TEST(Alignment, AReferenceInAnotherFrameScoresTheSameOnceAligned) {
  sim::IndoorScenario sc;
  sc.loops = 1;
  const core::Recording rec = sim::simulate(sc, 11);
  const eval::Reference truth = eval::truthReference(rec);
  // 14 degrees, as a MAP whose heading was fixed by dead reckoning: the reference's frame is
  // the truth's moved by T_ref_truth.
  const core::Se2d T_ref_truth(0.25, Eigen::Vector2d(1.5, -0.5));
  const eval::Reference rotated = eval::transformed(truth, T_ref_truth);
  for (const char* name : {"oc-ukf", "std-ekf"}) {
    SCOPED_TRACE(name);
    replay::EvaluationOptions against_rotated;
    against_rotated.reference = &rotated;
    const auto plain = replay::runAndScore(rec, name, against_rotated);
    replay::EvaluationOptions se2 = against_rotated;
    se2.align = eval::AlignmentMode::kSe2;
    const auto aligned = replay::runAndScore(rec, name, se2);
    replay::EvaluationOptions se2_truth = se2;
    se2_truth.reference = &truth;
    const auto aligned_truth = replay::runAndScore(rec, name, se2_truth);
    const auto& e = aligned.report.accuracy.errors;
    const auto& e_truth = aligned_truth.report.accuracy.errors;
    EXPECT_GT(plain.report.accuracy.errors.robot_position_rmse_m, 5 * e.robot_position_rmse_m);
    EXPECT_NEAR(e.robot_position_rmse_m, e_truth.robot_position_rmse_m, 1e-9);
    EXPECT_NEAR(e.robot_pose_nees / e_truth.robot_pose_nees, 1.0, 1e-9);
    EXPECT_NEAR(e.landmark_position_rmse_m, e_truth.landmark_position_rmse_m, 1e-9);
    EXPECT_EQ(aligned.report.alignment.mode, eval::AlignmentMode::kSe2);
    // The fitted T_ref_est is T_ref_truth * T_truth_est: its angle is 0.25 plus the estimate's
    // own small frame error.
    EXPECT_NEAR(aligned.report.alignment.T_ref_est.theta(),
                T_ref_truth.theta() + aligned_truth.report.alignment.T_ref_est.theta(), 1e-9);
    // first-pose: the first scored pose coincides, so its error vanishes.
    replay::EvaluationOptions first_pose = against_rotated;
    first_pose.align = eval::AlignmentMode::kFirstPose;
    const auto first = replay::runAndScore(rec, name, first_pose);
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
  // A reference in a frame turned by -0.24 rad: T_ref_truth.
  const core::Se2d T_ref_truth(-0.24, Eigen::Vector2d(0.3, 2.0));
  std::vector<core::Pose2> poses;
  for (const core::Pose2& p : rec.truth) poses.push_back(T_ref_truth * p);
  std::map<int, Eigen::Vector2d> lms;
  for (const auto& [id, p] : rec.truth_landmarks) lms[id] = T_ref_truth * p;
  const eval::ReferenceTruthError e = eval::referenceTruthError(rec, poses, lms);
  EXPECT_NEAR(e.heading_rmse_rad, 0.24, 1e-12);
  EXPECT_GT(e.position_rmse_m, 1.0);
  EXPECT_GT(e.landmark_rmse_m, 1.0);
  // The fit is T_truth_ref = T_ref_truth^-1: -0.24 rad undone, t = -R(0.24) (0.3, 2).
  EXPECT_NEAR(e.T_truth_ref.theta(), 0.24, 1e-12);
  const double c = std::cos(0.24), s = std::sin(0.24);
  EXPECT_NEAR(e.T_truth_ref.translation()(0), -(c * 0.3 - s * 2.0), 1e-9);
  EXPECT_NEAR(e.T_truth_ref.translation()(1), -(s * 0.3 + c * 2.0), 1e-9);
  EXPECT_LT(e.aligned_position_rmse_m + e.aligned_heading_rmse_rad + e.aligned_landmark_rmse_m,
            1e-9);
  core::Recording no_truth = rec;
  no_truth.truth.clear();
  EXPECT_THROW(eval::referenceTruthError(no_truth, poses, lms), std::invalid_argument);
}

}  // namespace
}  // namespace ocslam
