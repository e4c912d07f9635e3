// Data association (lib/ocslam/association): the provisional-landmark rule, gating and mutual
// exclusion, JCBB against nearest neighbour, and whole replays of recordings without ids (a
// simulated circle with injected clutter for every estimator, the raw Victoria Park log).
// This file holds the unit-tier cases (tests/README.md); the topic's other tiers are in
// data_association_dataset_test.cpp.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "ocslam/association/data_associator.h"
#include "ocslam/estimators/frame_prediction.h"
#include "ocslam/estimators/slam_state.h"
#include "ocslam/io/victoria_park_raw.h"
#include "ocslam/models/range_bearing_model.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/replay/replay_engine.h"
#include "ocslam/sim/simulator.h"
#include "test_support.h"
namespace ocslam {
namespace {

using association::AssociationMethod;
using association::AssociatorOptions;
using association::DataAssociator;
using association::Decision;

core::Observation rangeBearing(double range, double bearing, double sigma_range,
                               double sigma_bearing) {
  core::Observation o;
  o.z.resize(2);
  o.z << range, bearing;
  o.R = MeasCov::Zero(2, 2);
  o.R(0, 0) = sigma_range * sigma_range;
  o.R(1, 1) = sigma_bearing * sigma_bearing;
  return o;
}

/// A state with the robot at the origin (covariance P_RR) and uncorrelated landmarks.
estimators::SlamState stateWith(const Eigen::Matrix3d& P_RR,
                                const std::vector<std::pair<int, Eigen::Vector2d>>& landmarks,
                                double landmark_sigma) {
  estimators::SlamState s(core::Pose2::Zero(), P_RR);
  for (const auto& [id, p] : landmarks) {
    const Eigen::MatrixXd P_Lx = Eigen::MatrixXd::Zero(2, s.dim());
    s.addLandmark(id, p, P_Lx, landmark_sigma * landmark_sigma * Eigen::Matrix2d::Identity());
  }
  return s;
}

TEST(DataAssociator, RejectsOptionsOutOfRange) {
  AssociatorOptions o;
  o.gate_probability = 1.0;
  EXPECT_THROW(DataAssociator{o}, std::invalid_argument);
  o = {};
  o.new_landmark_probability = 0.5;  // below the gate
  EXPECT_THROW(DataAssociator{o}, std::invalid_argument);
  o = {};
  o.confirmations = 0;
  EXPECT_THROW(DataAssociator{o}, std::invalid_argument);
  o = {};
  o.provisional_window = 2;  // < confirmations = 3: nothing could ever be confirmed
  EXPECT_THROW(DataAssociator{o}, std::invalid_argument);
  EXPECT_NO_THROW(DataAssociator{});
}

TEST(DataAssociator, NeedsAnInvertibleModelForNewLandmarks) {
  DataAssociator assoc;
  const estimators::SlamState s(core::Pose2::Zero(), Eigen::Matrix3d::Identity());
  std::vector<core::Observation> frame(1);
  frame[0].z = MeasVec::Constant(1, 0.1);
  frame[0].R = MeasCov::Constant(1, 1, 0.01);
  EXPECT_THROW(assoc.associate(s, models::BearingOnlyModel(), frame), std::invalid_argument);
}

TEST(DataAssociator, ProvisionalRuleConfirmsOnTheThirdSightingAndDropsClutter) {
  const models::RangeBearingModel model;
  const estimators::SlamState empty(core::Pose2::Zero(), 1e-6 * Eigen::Matrix3d::Identity());
  DataAssociator assoc;  // 3 confirmations within 5 frames
  std::vector<core::Observation> frame;

  // Frames 0 and 1: a tree at (5, 0) and, in frame 0 only, clutter at (0, 4). Nothing enters
  // the map yet.
  frame = {rangeBearing(5.0, 0.0, 0.1, 0.01), rangeBearing(4.0, core::kPi / 2, 0.1, 0.01)};
  assoc.associate(empty, model, frame);
  EXPECT_EQ(frame[0].landmark_id, -1);
  EXPECT_EQ(frame[1].landmark_id, -1);
  EXPECT_EQ(assoc.decisions()[0], Decision::kProvisional);
  EXPECT_EQ(assoc.decisions()[1], Decision::kProvisional);
  EXPECT_EQ(assoc.candidateCount(), 2);
  frame = {rangeBearing(5.05, 0.005, 0.1, 0.01)};
  assoc.associate(empty, model, frame);
  EXPECT_EQ(frame[0].landmark_id, -1);
  EXPECT_EQ(assoc.counters().candidate_sightings, 1);

  // Frame 2: the third sighting makes the tree landmark 0, passed on with this sighting.
  frame = {rangeBearing(4.97, -0.004, 0.1, 0.01)};
  assoc.associate(empty, model, frame);
  EXPECT_EQ(frame[0].landmark_id, 0);
  EXPECT_EQ(assoc.decisions()[0], Decision::kNewLandmark);
  EXPECT_EQ(assoc.nextId(), 1);
  EXPECT_EQ(assoc.candidateCount(), 1);  // the clutter candidate

  // Frames 3 and 4: nothing. Frame 5: the clutter candidate (first seen in frame 0) expires.
  frame.clear();
  assoc.associate(empty, model, frame);
  assoc.associate(empty, model, frame);
  EXPECT_EQ(assoc.counters().clutter_dropped, 0);
  assoc.associate(empty, model, frame);
  EXPECT_EQ(assoc.counters().clutter_dropped, 1);
  EXPECT_EQ(assoc.candidateCount(), 0);

  // Sightings in frames 6, 9 and 11 are too far apart: the candidate from frame 6 expires in
  // frame 11, whose sighting starts a new one.
  const std::vector<int> sighting_frames = {6, 9, 11};
  for (int k = 6; k <= 11; ++k) {
    frame.clear();
    for (int f : sighting_frames)
      if (f == k) frame.push_back(rangeBearing(8.0, 1.0, 0.1, 0.01));
    assoc.associate(empty, model, frame);
    for (const core::Observation& o : frame) EXPECT_EQ(o.landmark_id, -1) << "frame " << k;
  }
  EXPECT_EQ(assoc.counters().clutter_dropped, 2);
  EXPECT_EQ(assoc.counters().candidates_started, 4);
  EXPECT_EQ(assoc.counters().new_landmarks, 1);
  EXPECT_EQ(assoc.nextId(), 1);

  assoc.reset();
  EXPECT_EQ(assoc.candidateCount(), 0);
  EXPECT_EQ(assoc.nextId(), 0);
  EXPECT_EQ(assoc.counters().frames, 0);
}

TEST(DataAssociator, MatchesMappedLandmarksWithMutualExclusion) {
  const models::RangeBearingModel model;
  // Landmark ids 7 at (5, 0) and 3 at (0, 6); the robot is well known.
  const estimators::SlamState s =
      stateWith(1e-4 * Eigen::Matrix3d::Identity(),
                {{7, Eigen::Vector2d(5, 0)}, {3, Eigen::Vector2d(0, 6)}}, 0.05);
  for (AssociationMethod method :
       {AssociationMethod::kNearestNeighbour, AssociationMethod::kJointCompatibility}) {
    AssociatorOptions o;
    o.method = method;
    DataAssociator assoc(o);
    std::vector<core::Observation> frame = {
        rangeBearing(6.02, core::kPi / 2 + 0.01, 0.1, 0.02),  // landmark 3
        rangeBearing(5.00, 0.00, 0.1, 0.02),                  // landmark 7, closer
        rangeBearing(5.12, 0.01, 0.1, 0.02),                  // landmark 7 again
        rangeBearing(5.40, 0.00, 0.1, 0.02),                  // ambiguous: d2 about 13
        rangeBearing(7.0, -2.0, 0.1, 0.02)};                  // far from both: new
    frame[0].landmark_id = 42;  // ids the frame carries are overwritten
    assoc.associate(s, model, frame);
    EXPECT_EQ(frame[0].landmark_id, 3);
    EXPECT_EQ(frame[1].landmark_id, 7);
    EXPECT_EQ(frame[2].landmark_id, -1);  // the landmark is taken: never twice in a frame
    EXPECT_EQ(frame[3].landmark_id, -1);
    EXPECT_EQ(frame[4].landmark_id, -1);
    EXPECT_EQ(assoc.decisions()[2], Decision::kAmbiguous);
    EXPECT_EQ(assoc.decisions()[3], Decision::kAmbiguous);
    EXPECT_EQ(assoc.decisions()[4], Decision::kProvisional);
    EXPECT_EQ(assoc.counters().matched, 2);
    EXPECT_EQ(assoc.counters().ambiguous_dropped, 2);
    EXPECT_EQ(assoc.counters().candidates_started, 1);
  }
}

TEST(DataAssociator, JointCompatibilityResolvesWhatNearestNeighbourSwaps) {
  // Two landmarks straight ahead at 5 m and 6 m, robot x uncertain (sigma 1 m). The robot is
  // really 0.6 m behind its estimate, so both trees appear 0.6 m farther: 5.6 and 6.6 m. Each
  // observation alone is compatible with both landmarks; the 5.6 m one is nearest to the 6 m
  // landmark, so nearest neighbour swaps the pair. Jointly the swap needs the two innovations
  // (-0.4 and +1.6 m) to share the robot error, which they cannot: JCBB keeps the right pairs.
  const models::RangeBearingModel model;
  const estimators::SlamState s =
      stateWith(Eigen::Vector3d(1.0, 1e-4, 1e-6).asDiagonal(),
                {{0, Eigen::Vector2d(5, 0)}, {1, Eigen::Vector2d(6, 0)}}, 0.01);
  const std::vector<core::Observation> frame = {rangeBearing(5.6, 0.0, 0.1, 0.01),
                                                rangeBearing(6.6, 0.0, 0.1, 0.01)};
  AssociatorOptions o;
  o.method = AssociationMethod::kNearestNeighbour;
  DataAssociator nn(o);
  std::vector<core::Observation> nn_frame = frame;
  nn.associate(s, model, nn_frame);
  EXPECT_EQ(nn_frame[0].landmark_id, 1);
  EXPECT_EQ(nn_frame[1].landmark_id, 0);

  o.method = AssociationMethod::kJointCompatibility;
  DataAssociator jcbb(o);
  std::vector<core::Observation> jc_frame = frame;
  jcbb.associate(s, model, jc_frame);
  EXPECT_EQ(jc_frame[0].landmark_id, 0);
  EXPECT_EQ(jc_frame[1].landmark_id, 1);
  EXPECT_EQ(jcbb.counters().jcbb_frames, 1);
  EXPECT_EQ(jcbb.counters().nn_fallback_frames, 0);

  // A frame above the JCBB size limit falls back to nearest neighbour.
  o.jcbb_max_observations = 1;
  DataAssociator limited(o);
  std::vector<core::Observation> limited_frame = frame;
  limited.associate(s, model, limited_frame);
  EXPECT_EQ(limited.counters().nn_fallback_frames, 1);
  EXPECT_EQ(limited_frame[0].landmark_id, 1);
}

TEST(DataAssociator, PredictIdsUsesThePredictedRobot) {
  const models::RangeBearingModel model;
  const estimators::SlamState s =
      stateWith(1e-4 * Eigen::Matrix3d::Identity(), {{4, Eigen::Vector2d(5, 0)}}, 0.01);
  DataAssociator assoc;
  const std::vector<core::Observation> frame = {rangeBearing(4.0, 0.0, 0.05, 0.01)};
  std::vector<int> ids = {99};
  estimators::FramePrediction at_origin;
  at_origin.robot.P_RR = 1e-4 * Eigen::Matrix3d::Identity();
  at_origin.landmarks = &s;
  assoc.predictIds(at_origin, model, frame, &ids);
  EXPECT_TRUE(ids.empty());  // 1 m off with sigmas of a few cm
  estimators::FramePrediction moved = at_origin;
  moved.robot.x = core::Pose2(1.0, 0.0, 0.0);
  assoc.predictIds(moved, model, frame, &ids);
  EXPECT_EQ(ids, std::vector<int>{4});
  EXPECT_EQ(assoc.counters().frames, 0);  // no side effects
}

/// A CircleScenario recording with ids stripped and clutter injected; `truth_ids` gets the
/// true id of every observation in recording order (-1 for clutter).
core::Recording strippedCircleWithClutter(std::vector<int>* truth_ids, int* clutter) {
  sim::CircleScenario sc;  // 10 loops, 20 landmarks, 5 m sensing range
  // Less noise than Table I: with 2% wheel noise the drift over a loop (about 1.5 m) exceeds the
  // spacing of some landmark pairs (0.8-0.9 m), and no association can close the loop reliably.
  sc.wheel_noise_fraction = 0.005;
  sc.range_noise_fraction = 0.05;
  sc.bearing_noise = 5.0 * core::kPi / 180.0;
  core::Recording rec = sim::simulate(sc, 7);
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  *clutter = 0;
  truth_ids->clear();
  for (core::Step& step : rec.steps) {
    for (core::Observation& o : step.observations) {
      truth_ids->push_back(o.landmark_id);
      o.landmark_id = -1;
    }
    if (unit(rng) < 0.3) {  // one false detection, uniform over the sensed annulus
      const double r2_min = sc.min_range * sc.min_range, r2_max = sc.max_range * sc.max_range;
      const double r = std::sqrt(r2_min + unit(rng) * (r2_max - r2_min));
      step.observations.push_back(rangeBearing(r, core::kPi * (2.0 * unit(rng) - 1.0),
                                               sc.range_noise_fraction * r, sc.bearing_noise));
      truth_ids->push_back(-1);
      ++*clutter;
    }
  }
  return rec;
}

TEST(DataAssociationReplay, SimulatedCircleRecoversTheCorrespondencesForEveryEstimator) {
  std::vector<int> truth_ids;
  int clutter = 0;
  const core::Recording rec = strippedCircleWithClutter(&truth_ids, &clutter);
  ASSERT_GT(clutter, 500);
  const int true_landmarks = static_cast<int>(rec.truth_landmarks.size());

  for (const registry::EstimatorDescriptor& d : registry::estimatorDescriptors()) {
    if (d.needs_truth) continue;  // ideal-ekf: needs the true landmark of every id
    const std::string& name = d.name;
    SCOPED_TRACE(name);
    auto est = registry::makeEstimator(name, {});
    DataAssociator assoc;
    replay::ReplayOptions options;
    options.associator = &assoc;
    const replay::ReplayResult res = replay::replay(rec, *est, options);
    ASSERT_TRUE(res.associated);
    ASSERT_EQ(res.associated_ids.size(), truth_ids.size());

    // Contingency of (mapped id, true id) over the true sightings given to the filter; the 1:1
    // correspondence pairs a mapped and a true landmark that are each other's majority.
    std::map<std::pair<int, int>, int> counts;
    int true_sightings = 0, passed = 0, clutter_passed = 0;
    for (std::size_t i = 0; i < truth_ids.size(); ++i) {
      const int mapped = res.associated_ids[i];
      if (truth_ids[i] < 0) {
        clutter_passed += mapped >= 0;
        continue;
      }
      ++true_sightings;
      if (mapped < 0) continue;
      ++passed;
      ++counts[{mapped, truth_ids[i]}];
    }
    std::map<int, std::pair<int, int>> majority_true, majority_mapped;  // -> (count, partner)
    for (const auto& [pair, n] : counts) {
      auto& t = majority_true[pair.first];
      if (n > t.first) t = {n, pair.second};
      auto& m = majority_mapped[pair.second];
      if (n > m.first) m = {n, pair.first};
    }
    int correct = 0;
    std::set<int> partnered;
    for (const auto& [pair, n] : counts)
      if (majority_true[pair.first].second == pair.second &&
          majority_mapped[pair.second].second == pair.first) {
        correct += n;
        partnered.insert(pair.second);
      }

    EXPECT_GT(passed, 0.95 * true_sightings);
    EXPECT_GT(correct, 0.98 * passed) << correct << " of " << passed;
    EXPECT_EQ(static_cast<int>(partnered.size()), true_landmarks);
    // The provisional rule keeps the clutter out of the map.
    EXPECT_GE(static_cast<int>(res.final_map.size()), true_landmarks);
    EXPECT_LE(static_cast<int>(res.final_map.size()), true_landmarks + 2);
    EXPECT_LT(clutter_passed, 0.05 * clutter);  // those are gated onto real landmarks
    EXPECT_GT(res.association.clutter_dropped, 0.8 * clutter);

    const association::AssociatorCounters& a = res.association;
    EXPECT_EQ(a.observations, static_cast<std::int64_t>(truth_ids.size()));
    EXPECT_EQ(a.new_landmarks, static_cast<std::int64_t>(res.final_map.size()));
    EXPECT_EQ(a.matched + a.new_landmarks, passed + clutter_passed);
    EXPECT_EQ(res.counters.initializations, a.new_landmarks);
    EXPECT_GT(res.association_cpu_time_s, 0.0);
    EXPECT_LE(res.association_cpu_time_s, res.cpu_time_s);

    const core::Pose2 error = res.trajectory.back().x - rec.truth.back();
    EXPECT_LT(error.head<2>().norm(), 0.5);
  }
}

TEST(DataAssociationReplay, TheOcEkfGetsThePredictedIdsOfTheNextPose) {
  // The OC-EKF's propagation linearises at a point that depends on the next pose's landmarks;
  // without the predicted ids it falls back to the current estimate, so the runs differ.
  std::vector<int> truth_ids;
  int clutter = 0;
  const core::Recording rec = strippedCircleWithClutter(&truth_ids, &clutter);
  core::Pose2 final_pose[2];
  for (int predict = 0; predict < 2; ++predict) {
    auto est = registry::makeEstimator("oc-ekf", {});
    DataAssociator assoc;
    replay::ReplayOptions options;
    options.associator = &assoc;
    options.predict_next_ids = predict == 1;
    final_pose[predict] = replay::replay(rec, *est, options).trajectory.back().x;
  }
  EXPECT_GT((final_pose[1] - final_pose[0]).norm(), 1e-9);
  EXPECT_LT((final_pose[1] - rec.truth.back()).head<2>().norm(), 0.5);
}

TEST(DataAssociationReplay, WithoutAnAssociatorUnassociatedObservationsAreSkipped) {
  std::vector<int> truth_ids;
  int clutter = 0;
  const core::Recording rec = strippedCircleWithClutter(&truth_ids, &clutter);
  auto est = registry::makeEstimator("oc-ekf", {});
  const replay::ReplayResult res = replay::replay(rec, *est);
  EXPECT_FALSE(res.associated);
  EXPECT_TRUE(res.final_map.empty());
  EXPECT_TRUE(res.associated_ids.empty());
  EXPECT_EQ(res.counters.updates, 0);
}
}  // namespace

}  // namespace ocslam
