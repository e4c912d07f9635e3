// Scoring paths of the replay, at library level with hand-computed expectations: a GPS file
// as the reference (io::loadPositionFixes, eval::gpsReference), the choice of scored landmarks
// of a MAP reference (eval::trajectoryReference), and runs that fail the state health checks
// (counted in failed_runs, left out of the Monte-Carlo averages and of the partial results).

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <tuple>

#include "ocslam/core/angles.h"
#include "ocslam/core/input_error.h"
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
  const replay::EstimatorRun run = replay::runAndScore(rec, "std-ekf", {}, &ref);
  ASSERT_EQ(run.failure_step, -1) << run.failure_reason;
  for (int k = 0; k < 4; ++k)
    ASSERT_LT((run.result.trajectory[k].x.head<2>() - Eigen::Vector2d(k, 0)).norm(), 1e-12);
  EXPECT_EQ(run.errors.valid, (std::vector<char>{1, 1, 1, 0}));
  ASSERT_TRUE(run.report.scored);
  EXPECT_FALSE(run.report.errors.has_heading);
  EXPECT_EQ(run.report.errors.scored_steps, 3u);
  // Squared errors 0, 0.1^2 + 1^2 and 0.5^2 over the three scored steps.
  EXPECT_NEAR(run.report.errors.robot_position_rmse_m, std::sqrt((0.0 + 1.01 + 0.25) / 3.0), 1e-12);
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
  const replay::EstimatorRun r1 = replay::runAndScore(rec, "oc-ekf", {}, &only_1);
  const replay::EstimatorRun r_all = replay::runAndScore(rec, "oc-ekf", {}, &all);
  ASSERT_TRUE(r1.report.scored && r_all.report.scored);
  EXPECT_TRUE(r1.report.errors.has_landmarks);
  EXPECT_NEAR(r1.report.errors.landmark_position_rmse_m, 1.0, 1e-12);
  // Per pose the mean of 1^2 and 3^2 over the two landmarks, then over the poses: sqrt(5).
  EXPECT_NEAR(r_all.report.errors.landmark_position_rmse_m, std::sqrt(5.0), 1e-12);
  EXPECT_EQ(r1.errors.landmark_count, (std::vector<int>{1, 1}));
  EXPECT_EQ(r_all.errors.landmark_count, (std::vector<int>{2, 2}));
  // A landmark id the estimator never mapped scores nothing.
  const eval::Reference none = eval::trajectoryReference(rec, poses, landmarks, {9});
  const replay::EstimatorRun r_none = replay::runAndScore(rec, "oc-ekf", {}, &none);
  EXPECT_EQ(r_none.errors.landmark_count, (std::vector<int>{0, 0}));
  EXPECT_FALSE(r_none.report.errors.has_landmarks);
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
    EXPECT_FALSE(bad.report.scored);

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
  EXPECT_FALSE(bad.report.scored);
  const replay::EstimatorRun good = replay::runAndScore(rec, "std-ekf", {});
  EXPECT_LT(good.failure_step, 0);
  EXPECT_TRUE(good.report.scored);
  // A single run reports the share of its steps inside the chi-square(3) 95 % band.
  int inside = 0;
  for (double e : good.errors.pose_nees) inside += e >= 0.2158 && e <= 9.3484;
  EXPECT_NEAR(good.report.pose_nees_in_band_fraction,
              static_cast<double>(inside) / good.errors.pose_nees.size(), 1e-12);
  EXPECT_GT(good.report.pose_nees_in_band_fraction, 0.5);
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
  const replay::EstimatorRun run = replay::runAndScore(rec, d.name, {}, &ref);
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
  EXPECT_FALSE(run.report.scored);
}

}  // namespace
}  // namespace ocslam

// ---- numbers at the edges of the value ranges through every app ------------------------------

namespace ocslam {
namespace {

/// The first `lines` lines of the bundled indoor recording, where the first record after line
/// 400 that starts with `prefix` keeps its first `keep` fields (tag, time, id) and gets `fields`
/// for the rest.
std::string indoorExcerpt(int lines, const std::string& prefix, int keep,
                          const std::string& fields) {
  std::ifstream in(testing::sourceDir() + "/data/indoor.clog");
  std::string out, line;
  bool replaced = false;
  bool cut = false;
  for (int n = 0; std::getline(in, line); ++n) {
    cut = cut || (n >= lines && line.rfind("ODOM ", 0) == 0);  // end after a whole step
    if (cut && line.rfind("KNOWN ", 0) != 0 && line.rfind("TRUTH_CORNER ", 0) != 0) continue;
    if (!replaced && n > 400 && line.rfind(prefix + " ", 0) == 0) {
      std::stringstream ss(line);
      std::string kept, token;
      for (int k = 0; k < keep && ss >> token; ++k) kept += token + " ";
      line = kept + fields;
      replaced = true;
    }
    out += line + "\n";
  }
  EXPECT_TRUE(replaced) << prefix;
  return out;
}

/// True when every estimator of a replay JSON has finite metrics or is flagged as failed.
void expectFiniteOrFlagged(const std::string& json_path, const std::string& what) {
  const nlohmann::json j = nlohmann::json::parse(testing::readFile(json_path));
  for (const auto& f : j.at("filters")) {
    if (!f.at("failure").is_null()) continue;
    for (const char* key : {"robot_position_rmse_m", "robot_pose_nees", "robot_heading_rmse_rad"})
      EXPECT_TRUE(f.at(key).is_number() && std::isfinite(f.at(key).get<double>()))
          << what << ": " << f.at("name") << " " << key << " = " << f.at(key);
  }
}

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
    EXPECT_EQ(run.report.failure_step, expected_step.at(name));
    EXPECT_FALSE(run.report.failure_reason.empty());
    EXPECT_FALSE(run.report.scored);  // no RMSE or NEES is reported for it
  }
  const replay::EstimatorRun ukf = replay::runAndScore(rec, "oc-ukf", {});
  EXPECT_EQ(ukf.report.failure_step, -1);
  EXPECT_TRUE(ukf.report.scored);
  EXPECT_LT(ukf.report.errors.robot_position_rmse_m, 1.0);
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
    if (run.report.failure_step >= 0) {
      EXPECT_FALSE(run.report.failure_reason.empty());
      EXPECT_FALSE(run.report.scored);
      std::printf("%s robot %d %s: failed at step %d (%s)\n", dataset, robot, name,
                  run.report.failure_step, run.report.failure_reason.c_str());
    } else {
      EXPECT_TRUE(run.report.final_pose.allFinite());
      EXPECT_EQ(run.report.scored, rec.hasTruth());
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

TEST(ValueRangeEdges, NoAppAbortsAndEveryPrintedNumberIsFiniteOrFlagged) {
  struct Edge {
    const char* name;
    const char* prefix;
    int keep;
    std::string fields;
  };
  const std::vector<Edge> edges = {
      {"smallest range", "CORNER", 3, "0.000001 0.779255 0.051213 0.0175"},
      {"largest range", "CORNER", 3, "1000000 0.779255 0.051213 0.0175"},
      {"fastest speed", "ODOM", 2, "10000 0.000767 0.00282842712474619 0.0141421356"},
      {"fastest turn", "ODOM", 2, "0.4 -10000 0.00282842712474619 0.0141421356"},
      {"truth at the edge", "TRUTH", 2, "1000000 -1000000 3"},
  };
  for (const Edge& e : edges) {
    testing::TempDir dir;
    const std::string input = dir / "edge.clog";
    std::ofstream(input) << indoorExcerpt(2600, e.prefix, e.keep, e.fields);
    const auto replay = testing::run(testing::appPath("ocslam-replay") + " -q -i " + input +
                                     " -f all,isam-like --json " + (dir / "r.json"));
    ASSERT_EQ(replay.status, 0) << e.name << "\n" << replay.output;  // the input is valid
    expectFiniteOrFlagged(dir / "r.json", e.name);
    const auto map = testing::run(testing::appPath("ocslam-map") + " -q -i " + input + " --out " +
                                  (dir / "map.ref"));
    // 0, or 1 when no initial guess is usable: never a signal (status -1 here).
    EXPECT_TRUE(map.status == 0 || map.status == 1) << e.name << "\n" << map.output;
    const auto obs = testing::run(testing::appPath("ocslam-observability") + " -q -i " + input +
                                  " --every 50 --json " + (dir / "o.json"));
    EXPECT_EQ(obs.status, 0) << e.name << "\n" << obs.output;
    EXPECT_EQ(obs.output.find("nan"), std::string::npos) << e.name << "\n" << obs.output;
  }
}

}  // namespace
}  // namespace ocslam
