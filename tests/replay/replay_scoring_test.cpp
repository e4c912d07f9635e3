// Scoring paths of the replay, at library level with hand-computed expectations: a GPS file
// as the reference (io::loadPositionFixes, eval::gpsReference), the choice of scored landmarks
// of a MAP reference (eval::trajectoryReference), and runs that fail the state health checks
// (counted in failed_runs, left out of the Monte-Carlo averages and of the partial results).
// This file holds the unit-tier cases (tests/README.md); the topic's other tiers are in
// replay_scoring_app_test.cpp, replay_scoring_dataset_test.cpp.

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

/// runAndScore's options for scoring against `reference`.
replay::EvaluationOptions against(const eval::Reference& reference) {
  replay::EvaluationOptions o;
  o.reference = &reference;
  return o;
}

TEST(GpsScoring, AGpsFileIsInterpolatedAndScoredAtTheStepsItCovers) {
  // The estimate is exactly (k, 0) at t = k (noise-free odometry, no measurements).
  const core::Recording rec = testing::straightLine(4, 1.0);
  testing::TempDir dir;
  testing::writeFile(dir / "gps.txt",
                     "# t x y\n"
                     "0 0 0\n"         // t = 0: an exact fix at the estimate
                     "0.95 1.0 1.0\n"  // t = 1: halfway between these two: (1.1, 1.0)
                     "1.05 1.2 1.0\n"
                     "2 2 0.5\n"    // t = 2: an exact fix 0.5 m off
                     "3.5 3 0\n");  // t = 3: 0.5 s from 2 and 1.5 s gap: no reference
  const std::vector<core::PositionFix> fixes = io::loadPositionFixes(dir / "gps.txt");
  ASSERT_EQ(fixes.size(), 5u);
  const eval::Reference ref = eval::gpsReference(rec, fixes, 0.1, 0.5);
  const replay::EstimatorRun run = replay::runAndScore(rec, "std-ekf", against(ref));
  ASSERT_EQ(run.failure_step, -1) << run.failure_reason;
  for (int k = 0; k < 4; ++k)
    ASSERT_LT((run.result.trajectory[k].x.head<2>() - Eigen::Vector2d(k, 0)).norm(), 1e-12);
  EXPECT_EQ(run.errors.valid, (std::vector<char>{1, 1, 1, 0}));
  ASSERT_TRUE(run.report.accuracy.scored);
  const eval::ErrorSummary& e = run.report.accuracy.errors;
  EXPECT_FALSE(e.has_heading);
  EXPECT_EQ(e.scored_steps, 3u);
  // Squared errors 0, 0.1^2 + 1^2 and 0.5^2 over the three scored steps.
  EXPECT_NEAR(e.robot_position_rmse_m, std::sqrt((0.0 + 1.01 + 0.25) / 3.0), 1e-12);
}

TEST(MapScoring, OnlyTheChosenLandmarksAreScored) {
  // Two landmarks mapped at pose 0 from the origin, at (4, 0) and (0, 5); the robot stands
  // still for a second pose. The reference puts them at (5, 0) (1 m off) and (0, 8) (3 m off).
  core::Recording rec = testing::straightLine(2, 0.0);
  core::Observation a, b;
  a.landmark_id = 1;
  a.z = Eigen::Vector2d(4.0, 0.0);
  a.R = Eigen::Vector2d(0.01, 1e-4).asDiagonal();
  b = a;
  b.landmark_id = 2;
  b.z = Eigen::Vector2d(5.0, core::kPi / 2);
  rec.steps[0].observations = {a, b};
  const std::vector<core::Pose2> poses(2, core::Pose2::Zero());
  const std::map<int, Eigen::Vector2d> landmarks = {{1, Eigen::Vector2d(5, 0)},
                                                    {2, Eigen::Vector2d(0, 8)}};
  const eval::Reference only_1 = eval::trajectoryReference(rec, poses, landmarks, {1});
  const eval::Reference all = eval::trajectoryReference(rec, poses, landmarks);
  const replay::EstimatorRun r1 = replay::runAndScore(rec, "oc-ekf", against(only_1));
  const replay::EstimatorRun r_all = replay::runAndScore(rec, "oc-ekf", against(all));
  ASSERT_TRUE(r1.report.accuracy.scored && r_all.report.accuracy.scored);
  EXPECT_TRUE(r1.report.accuracy.errors.has_landmarks);
  EXPECT_NEAR(r1.report.accuracy.errors.landmark_position_rmse_m, 1.0, 1e-12);
  // Per pose the mean of 1^2 and 3^2 over the two landmarks, then over the poses: sqrt(5).
  EXPECT_NEAR(r_all.report.accuracy.errors.landmark_position_rmse_m, std::sqrt(5.0), 1e-12);
  EXPECT_EQ(r1.errors.landmark_count, (std::vector<int>{1, 1}));
  EXPECT_EQ(r_all.errors.landmark_count, (std::vector<int>{2, 2}));
  // A landmark id the estimator never mapped scores nothing.
  const eval::Reference none = eval::trajectoryReference(rec, poses, landmarks, {9});
  const replay::EstimatorRun r_none = replay::runAndScore(rec, "oc-ekf", against(none));
  EXPECT_EQ(r_none.errors.landmark_count, (std::vector<int>{0, 0}));
  EXPECT_FALSE(r_none.report.accuracy.errors.has_landmarks);
}

// ---- runs that fail the health checks ------------------------------------------------------

sim::CircleScenario shortCircle() {
  sim::CircleScenario sc;
  sc.loops = 1;
  sc.landmarks = 8;
  return sc;
}

constexpr std::uint64_t kStudySeed = 5;

/// The recording of a run; run 1 of the study gets a NaN control halfway, so its state stops
/// being finite and fails the health checks.
core::Recording simulateWithPoisonedRun(std::uint64_t seed) {
  core::Recording rec = sim::simulate(shortCircle(), seed);
  if (seed == replay::runSeed(kStudySeed, 1))
    rec.steps[rec.steps.size() / 2].control(0) = std::numeric_limits<double>::quiet_NaN();
  return rec;
}

TEST(FailedRuns, AreCountedAndLeftOutOfTheAveragesAndThePartials) {
  const std::vector<std::string> names = {"std-ekf", "oc-ukf"};
  replay::MonteCarloOptions o;
  o.runs = 3;
  o.seed = kStudySeed;
  o.threads = 2;
  const replay::MonteCarloResult mc = replay::runMonteCarlo(simulateWithPoisonedRun, names, o);
  ASSERT_EQ(mc.estimators.size(), names.size());

  for (std::size_t e = 0; e < names.size(); ++e) {
    SCOPED_TRACE(names[e]);
    // Run 1 on its own: it fails, at the step after the NaN control.
    const core::Recording poisoned = simulateWithPoisonedRun(replay::runSeed(kStudySeed, 1));
    const replay::EstimatorRun bad = replay::runAndScore(poisoned, names[e], {});
    EXPECT_EQ(bad.failure_step, static_cast<int>(poisoned.steps.size() / 2) + 1);
    EXPECT_FALSE(bad.report.accuracy.scored);

    const replay::MonteCarloEstimatorResult& r = mc.estimators[e];
    EXPECT_EQ(r.failed_runs, 1);
    EXPECT_EQ(r.accumulator.runs(), 2);
    // The averages are those of runs 0 and 2 alone, bit for bit.
    eval::MonteCarloAccumulator good;
    for (int i : {0, 2})
      good.add(
          replay::runAndScore(simulateWithPoisonedRun(replay::runSeed(kStudySeed, i)), names[e], {})
              .errors);
    const eval::ErrorSummary got = r.accumulator.summary(), want = good.summary();
    EXPECT_EQ(got.robot_position_rmse_m, want.robot_position_rmse_m);
    EXPECT_EQ(got.robot_heading_rmse_rad, want.robot_heading_rmse_rad);
    EXPECT_EQ(got.robot_pose_nees, want.robot_pose_nees);
    EXPECT_EQ(got.landmark_position_rmse_m, want.landmark_position_rmse_m);
    EXPECT_EQ(got.landmark_position_nees, want.landmark_position_nees);
    EXPECT_TRUE(std::isfinite(got.robot_pose_nees));
  }

  // The partial result carries the failed run, and a merge keeps it out of the averages.
  testing::TempDir dir;
  const nlohmann::json study = {{"scenario", "short circle"}, {"runs", 3}};
  const nlohmann::json partial = output::partialJson(study, "t", {1, 1}, mc, 2);
  std::ofstream(dir / "p.json") << partial.dump();
  const output::MergedStudy merged = output::mergePartials({dir / "p.json"});
  ASSERT_EQ(merged.result.estimators.size(), names.size());
  for (std::size_t e = 0; e < names.size(); ++e) {
    EXPECT_EQ(merged.result.estimators[e].failed_runs, 1) << names[e];
    EXPECT_EQ(merged.result.estimators[e].accumulator.runs(), 2) << names[e];
    EXPECT_EQ(merged.result.estimators[e].accumulator.summary().robot_pose_nees,
              mc.estimators[e].accumulator.summary().robot_pose_nees)
        << names[e];
  }
  // A partial that lost the count (2 scored + 0 failed of 3 runs) is rejected.
  nlohmann::json lost = partial;
  lost["filters"][0]["failed_runs"] = 0;
  std::ofstream(dir / "lost.json") << lost.dump();
  EXPECT_THROW(output::mergePartials({dir / "lost.json"}), core::InputError);
}

// ---- no accepted input aborts a run -------------------------------------------------------

/// An estimator that throws at its 50th propagation (a stand-in for any internal error).
class ThrowsAtStep50 final : public estimators::Estimator {
 public:
  explicit ThrowsAtStep50(const estimators::EstimatorOptions& o) : Estimator(o) {}
  std::string name() const override { return "test-throws-at-50"; }
  void propagate(const ControlVec& o, const ControlCov&, double dt) override {
    if (++step_ == 50) throw std::runtime_error("internal failure for the test");
    state_.setRobot(motion_->propagate(state_.robot(), o, dt));
  }
  estimators::ObservationOutcome observe(const core::Observation&) override {
    return estimators::ObservationOutcome::kSkipped;
  }
};

TEST(FailedRuns, AnEstimatorThatThrowsFailsItsRunAndTheOthersKeepTheirs) {
  registry::EstimatorDescriptor d;
  d.name = "test-throws-at-50";
  d.description = "throws at step 50 (a test of the failure path)";
  d.make = [](const estimators::EstimatorOptions& o) -> std::unique_ptr<estimators::Estimator> {
    return std::make_unique<ThrowsAtStep50>(o);
  };
  d.in_all = false;
  registry::registerEstimator(d);
  const core::Recording rec = sim::simulate(shortCircle(), 3);
  const replay::EstimatorRun bad = replay::runAndScore(rec, "test-throws-at-50", {});
  EXPECT_EQ(bad.failure_step, 50);
  EXPECT_NE(bad.failure_reason.find("internal failure for the test"), std::string::npos);
  EXPECT_FALSE(bad.report.accuracy.scored);
  ASSERT_TRUE(bad.report.run.has_value());
  EXPECT_EQ(bad.report.run->failure_step, 50);
  const replay::EstimatorRun good = replay::runAndScore(rec, "std-ekf", {});
  EXPECT_LT(good.failure_step, 0);
  EXPECT_TRUE(good.report.accuracy.scored);
  // A single run reports the share of its steps inside the chi-square(3) 95 % band.
  int inside = 0;
  for (double e : good.errors.pose_nees) inside += e >= 0.2158 && e <= 9.3484;
  ASSERT_TRUE(good.report.accuracy.pose_nees_in_band_fraction.has_value());
  EXPECT_NEAR(*good.report.accuracy.pose_nees_in_band_fraction,
              static_cast<double>(inside) / good.errors.pose_nees.size(), 1e-12);
  EXPECT_GT(*good.report.accuracy.pose_nees_in_band_fraction, 0.5);
}

// Fails its health check at step 50 (a non-finite pose) and keeps running.
class NonFiniteFromStep50 final : public estimators::Estimator {
 public:
  explicit NonFiniteFromStep50(const estimators::EstimatorOptions& o) : Estimator(o) {}
  std::string name() const override { return "test-non-finite-from-50"; }
  void propagate(const ControlVec& o, const ControlCov&, double dt) override {
    core::Pose2 x = motion_->propagate(state_.robot(), o, dt);
    if (++step_ >= 50) x.setConstant(std::numeric_limits<double>::quiet_NaN());
    state_.setRobot(x);
  }
  estimators::ObservationOutcome observe(const core::Observation&) override {
    return estimators::ObservationOutcome::kSkipped;
  }
};

TEST(FailedRuns, TheTrajectoryCsvOfAFailedRunHasNoErrorsAfterTheFailure) {
  // A failed run is scored up to its failure only; the CSV's error cells of the later steps
  // are empty (they used to be read past the end of the per-step errors).
  registry::EstimatorDescriptor d;
  d.name = "test-non-finite-from-50";
  d.description = "a non-finite pose from step 50 on (a test of the failure path)";
  d.make = [](const estimators::EstimatorOptions& o) -> std::unique_ptr<estimators::Estimator> {
    return std::make_unique<NonFiniteFromStep50>(o);
  };
  d.in_all = false;
  registry::registerEstimator(d);
  const core::Recording rec = sim::simulate(shortCircle(), 3);
  const eval::Reference ref = eval::truthReference(rec);
  const replay::EstimatorRun run = replay::runAndScore(rec, d.name, against(ref));
  ASSERT_EQ(run.failure_step, 50);
  ASSERT_EQ(run.result.trajectory.size(), rec.steps.size());
  ASSERT_EQ(run.errors.position_sq.size(), 50u);
  testing::TempDir dir;
  const std::string path = dir.path() + "/run.csv";
  output::writeTrajectoryCsv(path, run, &ref);
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  int row = 0;
  while (std::getline(in, line)) {
    // The last three cells: position_sq_error, heading_sq_error, pose_nees.
    const std::size_t cut = line.rfind(',', line.rfind(',', line.rfind(',') - 1) - 1);
    const std::string errors = line.substr(cut + 1);
    if (row < 50) {
      EXPECT_NE(errors, ",,") << "step " << row;
      EXPECT_GE(std::stod(errors), 0.0) << "step " << row;
    } else {
      EXPECT_EQ(errors, ",,") << "step " << row;
    }
    ++row;
  }
  EXPECT_EQ(row, static_cast<int>(rec.steps.size()));
}

TEST(FailedRuns, TheSmootherNeverHandsANonFiniteEstimateToCeres) {
  // A NaN control at step 125: before, the re-solve at step 200 aborted the process inside Ceres
  // ("PlusJacobian computation failed for x: -nan"). Now the run fails the health check.
  core::Recording rec = sim::simulate(shortCircle(), 3);
  ASSERT_GT(rec.steps.size(), 220u);
  rec.steps[125].control(0) = std::numeric_limits<double>::quiet_NaN();
  const replay::EstimatorRun run = replay::runAndScore(rec, "isam-like", {});
  EXPECT_GE(run.failure_step, 125);
  EXPECT_LE(run.failure_step, 127);
  EXPECT_FALSE(run.report.accuracy.scored);
}

// ---- one replay per runAndScore, aligned or not ---------------------------------------------

int counted_resets = 0, counted_propagations = 0;

/// The Std-EKF, counting its resets and propagations.
class CountingEkf final : public estimators::Estimator {
 public:
  explicit CountingEkf(const estimators::EstimatorOptions& o)
      : Estimator(o), ekf_(registry::makeEstimator("std-ekf", o)) {}
  std::string name() const override { return "test-counting-ekf"; }
  void reset(const core::Recording& recording) override {
    ++counted_resets;
    ekf_->reset(recording);
    state_ = ekf_->state();
  }
  void propagate(const ControlVec& o, const ControlCov& Q, double dt) override {
    ++counted_propagations;
    ekf_->propagate(o, Q, dt);
    state_ = ekf_->state();
  }
  estimators::ObservationOutcome observe(const core::Observation& obs) override {
    const estimators::ObservationOutcome outcome = ekf_->observe(obs);
    state_ = ekf_->state();
    return outcome;
  }

 private:
  std::unique_ptr<estimators::Estimator> ekf_;
};

TEST(RunAndScore, AnAlignedRunReplaysOnceAndScoresAsAFitThenAPlainRunWould) {
  registry::EstimatorDescriptor d;
  d.name = "test-counting-ekf";
  d.description = "the Std-EKF, counting its resets and propagations";
  d.make = [](const estimators::EstimatorOptions& o) -> std::unique_ptr<estimators::Estimator> {
    return std::make_unique<CountingEkf>(o);
  };
  d.in_all = false;
  registry::registerEstimator(d);
  sim::IndoorScenario sc;
  sc.loops = 1;
  const core::Recording rec = sim::simulate(sc, 11);
  // A reference in another frame (14 degrees and 1.6 m off the truth's), with landmarks.
  const eval::Reference rotated =
      eval::transformed(eval::truthReference(rec), core::Se2d(0.25, Eigen::Vector2d(1.5, -0.5)));
  for (const eval::AlignmentMode mode :
       {eval::AlignmentMode::kSe2, eval::AlignmentMode::kFirstPose}) {
    SCOPED_TRACE(eval::alignmentModeName(mode));
    counted_resets = counted_propagations = 0;
    replay::EvaluationOptions o = against(rotated);
    o.align = mode;
    const replay::EstimatorRun run = replay::runAndScore(rec, d.name, o);
    EXPECT_EQ(counted_resets, 1);
    EXPECT_EQ(counted_propagations, static_cast<int>(rec.steps.size()) - 1);
    ASSERT_EQ(run.failure_step, -1) << run.failure_reason;
    // The second method, what runAndScore did before: the alignment fitted on the trajectory,
    // then a second, plain run scored against the reference moved into the estimate's frame.
    // The same numbers to the last bit.
    std::vector<core::Pose2> trajectory;
    for (const replay::StepEstimate& s : run.result.trajectory) trajectory.push_back(s.x);
    const std::optional<core::Se2d> T_ref_est = eval::fitAlignment(mode, trajectory, rotated);
    ASSERT_TRUE(T_ref_est.has_value());
    const eval::Reference moved = eval::transformed(rotated, T_ref_est->inverse());
    const replay::EstimatorRun plain = replay::runAndScore(rec, "std-ekf", against(moved));
    EXPECT_EQ(run.errors.valid, plain.errors.valid);
    EXPECT_EQ(run.errors.position_sq, plain.errors.position_sq);
    EXPECT_EQ(run.errors.heading_sq, plain.errors.heading_sq);
    EXPECT_EQ(run.errors.pose_nees, plain.errors.pose_nees);
    EXPECT_EQ(run.errors.position_var, plain.errors.position_var);
    EXPECT_EQ(run.errors.heading_var, plain.errors.heading_var);
    EXPECT_EQ(run.errors.landmark_sq, plain.errors.landmark_sq);
    EXPECT_EQ(run.errors.landmark_nees, plain.errors.landmark_nees);
    EXPECT_EQ(run.errors.landmark_count, plain.errors.landmark_count);
    EXPECT_GT(run.errors.landmark_count.back(), 0);  // landmarks were scored
    EXPECT_EQ(run.report.alignment.mode, mode);
    EXPECT_EQ(run.report.alignment.T_ref_est.theta(), T_ref_est->theta());
    EXPECT_EQ(run.report.accuracy.errors.robot_position_rmse_m,
              plain.report.accuracy.errors.robot_position_rmse_m);
  }
}
}  // namespace

}  // namespace ocslam
