// The iSAM 1.6 estimator (isam-1.6, batch/isam16.h) against a dense reference written in the
// tests (isam16_fixtures.h), with its own linearisation code and Eigen's dense Cholesky, that
// does iSAM 1.6's schedule step by step: at a batch step every factor relinearised at the
// current estimate and exactly one Gauss-Newton step of the dense normal equations; between
// batch steps the new factors' rows appended at their stale linearisation points and the whole
// system solved. The estimate at every step and the marginals (the inverse of that dense
// information matrix) must agree to 1e-9; between batch steps the estimate is not the MAP of
// the prefix, and the gap is the stale linearisation (docs/estimators.md, "iSAM 1.6
// (isam-1.6)"). The invariant suite (estimators/estimator_invariants_test.cpp) also runs it.
// This file holds the unit-tier cases; the Victoria Park excerpt is in isam16_dataset_test.cpp.

#include "ocslam/batch/isam16.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "isam16_fixtures.h"
#include "ocslam/core/angles.h"
#include "ocslam/models/range_bearing_model.h"
#include "ocslam/models/relative_pose_model.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/replay/monte_carlo.h"
#include "ocslam/replay/replay_engine.h"
#include "ocslam/sim/simulator.h"

namespace ocslam {
namespace {

// A gap to the MAP that is the linearisation's, not rounding's.
constexpr double kVisibleGap = 1e-3;  // m
// Gauss-Newton's contraction on the hand-built loop: each step relinearised at the current
// estimate lands at least this much closer to the MAP (measured: 20 and 100).
constexpr double kFreshStepGain = 10.0;
// With every row fresh (mod_batch 1) the gap to the MAP is a fraction of the stale one over a
// run (measured: 1.2 mm against 6.5 mm RMS).
constexpr double kStaleGapRatio = 3.0;

struct Schedule {
  int mod_batch;
  int mod_solve;
  bool cartesian;
};

class Isam16Schedules : public ::testing::TestWithParam<Schedule> {};

INSTANTIATE_TEST_SUITE_P(Isam16, Isam16Schedules,
                         ::testing::Values(Schedule{7, 1, false}, Schedule{7, 1, true},
                                           Schedule{100, 1, false}, Schedule{1, 1, false},
                                           Schedule{6, 4, false}),
                         [](const auto& info) {
                           return "batch" + std::to_string(info.param.mod_batch) + "_solve" +
                                  std::to_string(info.param.mod_solve) +
                                  (info.param.cartesian ? "_cartesian" : "_range_bearing");
                         });

TEST_P(Isam16Schedules, EveryStepEqualsTheDenseReferenceEstimateAndMarginal) {
  const Schedule sc = GetParam();
  const core::Recording rec = handBuiltRecording(30, sc.cartesian);
  batch::Isam16Options o;
  o.mod_batch = sc.mod_batch;
  o.mod_solve = sc.mod_solve;
  batch::Isam16 est({}, o);
  DenseIsam16 dense(sc.mod_batch, sc.mod_solve, sc.cartesian);
  double worst_estimate = 0.0, worst_marginal = 0.0;
  runSideBySide(
      rec, &est, &dense, [&](int k, const estimators::SlamState& s, const DenseIsam16& d) {
        const Eigen::VectorXd ref = d.state();
        ASSERT_EQ(s.dim(), ref.size()) << "k = " << k;
        worst_estimate = std::max(worst_estimate, stateGap(s, ref));
        const Eigen::MatrixXd M = d.marginal();
        const double scale = M.diagonal().maxCoeff();
        worst_marginal = std::max(worst_marginal, maxAbs(Eigen::MatrixXd(s.cov()) - M) / scale);
        EXPECT_LT(stateGap(s, ref), kAgreement) << "k = " << k;
        EXPECT_LT(maxAbs(Eigen::MatrixXd(s.cov()) - M), kAgreement * scale) << "k = " << k;
      });
  // Batch steps exactly where the schedule puts them (step 0's is no work).
  std::vector<int> expected;
  for (int k = sc.mod_batch; k < static_cast<int>(rec.steps.size()); k += sc.mod_batch)
    expected.push_back(k);
  EXPECT_EQ(est.isamCounters().batch_steps_at, expected);
  RecordProperty("worst_estimate", scientific(worst_estimate));
  RecordProperty("worst_marginal", scientific(worst_marginal));
}

TEST(Isam16, BetweenBatchStepsTheEstimateIsNotTheMapAndTheGapIsTheStaleLinearisation) {
  // No batch step after step 0 (mod_batch 100 over 30 steps): every row stays where it was
  // linearised. At every step the estimate is the dense reference's (the test above), yet it is
  // not the MAP of the prefix. The same factors relinearised at that very estimate close the
  // gap by Gauss-Newton's contraction, each relinearisation at least kFreshStepGain times
  // closer: what separates the estimate from the MAP is the stale linearisation points alone
  // (re-solving the stale system, a linear one, gives the estimate back).
  const core::Recording rec = handBuiltRecording(30, false);
  batch::Isam16Options o;
  o.mod_batch = 100;
  batch::Isam16 est({}, o);
  DenseIsam16 dense(100, 1, false);
  int checked = 0;
  runSideBySide(
      rec, &est, &dense, [&](int k, const estimators::SlamState& s, const DenseIsam16& d) {
        ASSERT_LT(stateGap(s, d.state()), kAgreement) << "k = " << k;
        if (k < 10) return;  // once every landmark's rows are a few steps stale
        const Eigen::VectorXd map = d.stateOf(d.map(d.estimate()));
        const Eigen::VectorXd once = d.freshStep(d.estimate());
        const double gap = stateGap(s, map);
        const double gap_once = (d.stateOf(once) - map).lpNorm<Eigen::Infinity>();
        const double gap_twice = (d.stateOf(d.freshStep(once)) - map).lpNorm<Eigen::Infinity>();
        EXPECT_GT(gap, kVisibleGap) << "k = " << k;
        EXPECT_LT(gap_once * kFreshStepGain, gap) << "k = " << k;
        EXPECT_LT(gap_twice * kFreshStepGain, gap_once) << "k = " << k;
        ++checked;
      });
  EXPECT_EQ(checked, 20);
}

TEST(Isam16, WithModBatchOneEachStepIsOneGaussNewtonStepFromThePreviousEstimate) {
  // mod_batch = 1: every step is a batch step, i.e. all factors relinearised at the previous
  // step's estimate (the new pose and landmarks at their starting values) and one Gauss-Newton
  // step, x_k = x_prev [+] H(x_prev)^-1 g(x_prev), written out here without the schedule. No
  // row is ever stale, and the gap to the MAP of the prefix left is one Gauss-Newton step's: over
  // the run it is several times smaller than with the rows left stale (mod_batch 100).
  const core::Recording rec = handBuiltRecording(30, false);
  batch::Isam16Options o;
  o.mod_batch = 1;
  batch::Isam16 one({}, o);
  o.mod_batch = 100;
  batch::Isam16 stale({}, o);
  std::vector<Eigen::VectorXd> stale_states;
  replay::replay(rec, stale,
                 [&](int, const estimators::SlamState& s) { stale_states.push_back(s.mean()); });
  DenseIsam16 dense(1, 1, false);
  double sq_one = 0.0, sq_stale = 0.0;
  dense.reset(rec.start);
  replay::replay(rec, one, [&](int k, const estimators::SlamState& s) {
    if (k > 0) dense.propagate(rec.steps[k - 1].control, rec.steps[k - 1].Q);
    for (const core::Observation& obs : rec.steps[k].observations) dense.observe(obs);
    const Eigen::VectorXd x = dense.freshStep(dense.estimate());
    dense.endStep(k);  // the schedule's batch step: the same step
    EXPECT_LT(stateGap(s, dense.stateOf(x)), kAgreement) << "k = " << k;
    const Eigen::VectorXd map = dense.stateOf(dense.map(x));
    sq_one += std::pow(stateGap(s, map), 2);
    Eigen::VectorXd d = stale_states[k] - map;
    d(2) = core::wrapAngle(d(2));
    sq_stale += std::pow(d.lpNorm<Eigen::Infinity>(), 2);
  });
  EXPECT_EQ(one.isamCounters().batch_steps, static_cast<int>(rec.steps.size()) - 1);
  EXPECT_GT(std::sqrt(sq_stale), kStaleGapRatio * std::sqrt(sq_one));
}

TEST(Isam16, CountsItsRowsAndSplitsItsTime) {
  // By hand: pose 0's prior (3 rows), 3 odometry rows per step that is not a batch step (a batch
  // step refactorises instead), 2 rows per measurement; a back substitution after every
  // propagation and every measurement between batch steps.
  const core::Recording rec = handBuiltRecording(30, false);
  batch::Isam16Options o;
  o.mod_batch = 10;
  batch::Isam16 est({}, o);
  const replay::ReplayResult r = replay::replay(rec, est);
  long long measurements = 0;
  for (const core::Step& s : rec.steps)
    measurements += static_cast<long long>(s.observations.size());
  const int steps = static_cast<int>(rec.steps.size());
  const int batch_steps = (steps - 1) / 10;  // 10, 20
  const batch::Isam16Counters& c = est.isamCounters();
  EXPECT_EQ(c.batch_steps, batch_steps);
  EXPECT_EQ(c.givens_rows, 3 + 3LL * (steps - 1 - batch_steps) + 2 * measurements);
  EXPECT_EQ(c.back_substitutions, (steps - 1 - batch_steps) + measurements);
  EXPECT_EQ(c.full_back_substitutions, batch_steps);  // the estimates a batch step starts from
  EXPECT_EQ(r.counters.updates + r.counters.initializations, measurements);
  const std::optional<estimators::CpuSplit> split = est.cpuSplit();
  ASSERT_TRUE(split.has_value());
  EXPECT_EQ(split->batch_s, c.batch_cpu_s);
  EXPECT_EQ(split->covariance_s, c.covariance_cpu_s);
  EXPECT_LE(c.batch_cpu_s + c.givens_cpu_s + c.back_substitution_cpu_s + c.covariance_cpu_s,
            r.cpu_time_s);
}

TEST(Isam16, IsRegisteredAsIsam16AndRunsOnlyWhenNamed) {
  EXPECT_EQ(registry::makeEstimator("isam-1.6", {})->name(), "isam-1.6");
  EXPECT_TRUE(registry::onlyWhenNamed("isam-1.6"));
  const std::vector<std::string> all = registry::parseEstimatorList("all", true);
  EXPECT_EQ(std::find(all.begin(), all.end(), "isam-1.6"), all.end());
  const std::vector<std::string> named =
      registry::parseEstimatorList("oc-ukf,isam-like,isam-1.6", false);
  EXPECT_EQ(named, (std::vector<std::string>{"oc-ukf", "isam-like", "isam-1.6"}));
}

TEST(Isam16, RunsARankTwoOdometryMonteCarloStudy) {
  // The Table I circle (unicycle odometry: a stiff lateral direction) through the Monte Carlo
  // driver beside the Std-EKF: no run fails, and the errors are of the Std-EKF's size on the
  // same runs (measured: 1.59 m against 1.62 m position RMSE, pose NEES 2.9 against 3.9).
  sim::CircleScenario sc;
  sc.loops = 1;
  auto simulate_run = [sc](std::uint64_t s) { return sim::simulate(sc, s); };
  replay::MonteCarloOptions mo;
  mo.runs = 3;
  mo.seed = 4;
  mo.threads = 1;
  const auto mc = replay::runMonteCarlo(simulate_run, {"std-ekf", "isam-1.6"}, mo);
  ASSERT_EQ(mc.estimators.size(), 2u);
  EXPECT_EQ(mc.estimators[1].name, "isam-1.6");
  EXPECT_EQ(mc.estimators[1].failed_runs, 0);
  const eval::ErrorSummary ekf = mc.estimators[0].accumulator.summary();
  const eval::ErrorSummary s = mc.estimators[1].accumulator.summary();
  EXPECT_LT(s.robot_position_rmse_m, 1.5 * ekf.robot_position_rmse_m);
  EXPECT_GT(s.robot_position_rmse_m, ekf.robot_position_rmse_m / 1.5);
  EXPECT_GT(s.robot_pose_nees, 1.0);   // its own marginal: neither degenerate ...
  EXPECT_LT(s.robot_pose_nees, 10.0);  // ... nor wildly overconfident
}

}  // namespace
}  // namespace ocslam
