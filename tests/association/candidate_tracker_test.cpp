// The provisional-landmark rule (association/candidate_tracker.h) on newcomers placed by hand:
// a Cartesian sensor on a robot at the origin puts each newcomer at its measurement with its
// measurement covariance, so the fused candidates can be written down.

#include "ocslam/association/candidate_tracker.h"

#include <gtest/gtest.h>

#include <vector>

#include "ocslam/models/range_bearing_model.h"

namespace ocslam {
namespace {

using association::AssociatorOptions;
using association::CandidateTracker;
using association::Decision;

// Information-weighted means of a few decimals: exact up to their rounding in binary.
constexpr double kDecimalRounding = 1e-12;

core::Observation at(double x, double y, double variance) {
  core::Observation o;
  o.z = Eigen::Vector2d(x, y);
  o.R = variance * Eigen::Matrix2d::Identity();
  return o;
}

/// One frame of `observations`, every one a newcomer; returns the decisions.
std::vector<Decision> frame(CandidateTracker& tracker,
                            std::vector<core::Observation>& observations) {
  const models::CartesianModel model;
  std::vector<int> newcomers;
  for (int i = 0; i < static_cast<int>(observations.size()); ++i) newcomers.push_back(i);
  std::vector<Decision> decisions(observations.size(), Decision::kAmbiguous);
  for (core::Observation& o : observations) o.landmark_id = -1;
  tracker.update(core::Pose2::Zero(), model, newcomers, observations, decisions);
  return decisions;
}

TEST(CandidateTracker, FusesSightingsConfirmsTheThirdAndDropsClutterAndDuplicates) {
  CandidateTracker tracker(AssociatorOptions{});  // 3 sightings within 5 frames, gate 0.99
  std::vector<core::Observation> obs;

  // Frame 0: a tree at (5, 0) and clutter at (0, 4) start two candidates.
  obs = {at(5.0, 0.0, 0.01), at(0.0, 4.0, 0.01)};
  EXPECT_EQ(frame(tracker, obs),
            (std::vector<Decision>{Decision::kProvisional, Decision::kProvisional}));
  ASSERT_EQ(tracker.candidates().size(), 2u);
  EXPECT_EQ(tracker.counters().candidates_started, 2);

  // Frame 1: the tree at (5.1, 0): d2 = 0.1^2 / (0.01 + 0.01) = 0.5 <= chi2(2, 0.99) = 9.21, a
  // second sighting, fused by information weighting: equal weights, so the mean (5.05, 0) and
  // covariance 0.005 I. A second detection of it in the same frame, at (5.12, 0), is a
  // duplicate; one at (8, 0) (d2 = 450) starts a third candidate.
  obs = {at(5.1, 0.0, 0.01), at(5.12, 0.0, 0.01), at(8.0, 0.0, 0.01)};
  EXPECT_EQ(frame(tracker, obs),
            (std::vector<Decision>{Decision::kProvisional, Decision::kAmbiguous,
                                   Decision::kProvisional}));
  ASSERT_EQ(tracker.candidates().size(), 3u);
  const CandidateTracker::Candidate& tree = tracker.candidates()[0];
  EXPECT_EQ(tree.sightings, 2);
  EXPECT_NEAR(tree.p.x(), 5.05, kDecimalRounding);
  EXPECT_NEAR(tree.p.y(), 0.0, kDecimalRounding);
  EXPECT_NEAR(tree.P(0, 0), 0.005, kDecimalRounding);
  EXPECT_NEAR(tree.P(0, 1), 0.0, kDecimalRounding);
  EXPECT_NEAR(tree.P(1, 1), 0.005, kDecimalRounding);
  EXPECT_EQ(tracker.counters().candidate_sightings, 1);
  EXPECT_EQ(tracker.counters().duplicates_dropped, 1);

  // Frame 2: the third sighting, at (4.95, 0) (d2 = 0.1^2 / 0.015), confirms the tree: that
  // observation gets the first id and the candidate leaves the tracker.
  obs = {at(4.95, 0.0, 0.01)};
  EXPECT_EQ(frame(tracker, obs), std::vector<Decision>{Decision::kNewLandmark});
  EXPECT_EQ(obs[0].landmark_id, 0);
  EXPECT_EQ(tracker.nextId(), 1);
  EXPECT_EQ(tracker.counters().new_landmarks, 1);
  ASSERT_EQ(tracker.candidates().size(), 2u);  // the clutter and the one at (8, 0)

  // Frames 3 and 4: nothing. Frame 5: the clutter, first seen in frame 0, has had its 5 frames.
  for (int k = 3; k <= 4; ++k) {
    obs.clear();
    frame(tracker, obs);
  }
  EXPECT_EQ(tracker.counters().clutter_dropped, 0);
  obs.clear();
  frame(tracker, obs);
  EXPECT_EQ(tracker.counters().clutter_dropped, 1);
  ASSERT_EQ(tracker.candidates().size(), 1u);
  EXPECT_EQ(tracker.candidates()[0].p, Eigen::Vector2d(8.0, 0.0));

  tracker.reset();
  EXPECT_TRUE(tracker.candidates().empty());
  EXPECT_EQ(tracker.nextId(), 0);
  EXPECT_EQ(tracker.counters().candidates_started, 0);
}

TEST(CandidateTracker, AnAbsoluteDistanceCapAndASingleConfirmation) {
  // With candidate_max_distance 0.05 m, a sighting 0.1 m away (d2 0.5, inside the gate) is
  // another candidate; with one confirmation every newcomer is a landmark at once.
  AssociatorOptions capped;
  capped.candidate_max_distance = 0.05;
  CandidateTracker tracker(capped);
  std::vector<core::Observation> obs = {at(5.0, 0.0, 0.01)};
  frame(tracker, obs);
  obs = {at(5.1, 0.0, 0.01)};
  frame(tracker, obs);
  EXPECT_EQ(tracker.candidates().size(), 2u);
  EXPECT_EQ(tracker.counters().candidate_sightings, 0);

  AssociatorOptions at_once;
  at_once.confirmations = 1;
  CandidateTracker immediate(at_once);
  obs = {at(5.0, 0.0, 0.01), at(0.0, 4.0, 0.01)};
  EXPECT_EQ(frame(immediate, obs),
            (std::vector<Decision>{Decision::kNewLandmark, Decision::kNewLandmark}));
  EXPECT_EQ(obs[0].landmark_id, 0);
  EXPECT_EQ(obs[1].landmark_id, 1);
  EXPECT_TRUE(immediate.candidates().empty());
}

}  // namespace
}  // namespace ocslam
