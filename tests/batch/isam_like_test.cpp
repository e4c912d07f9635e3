// The incremental smoother (isam-like): zero noise gives the truth, it is causal (the estimate
// at step k does not depend on later data), it re-solves every N steps and reports finite NEES
// from its newest-pose and landmark marginals. The invariant suite
// (estimator_invariants_test.cpp) also runs it (PSD covariance, bit-identical repeats).
// This file holds the unit-tier cases (tests/README.md); the topic's other tiers are in
// isam_like_dataset_test.cpp.

#include "ocslam/batch/isam_like.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "isam_like_fixtures.h"
#include "ocslam/batch/map_problem.h"
#include "ocslam/core/angles.h"
#include "ocslam/core/cpu_clock.h"
#include "ocslam/eval/truth_metrics.h"
#include "ocslam/io/victoria_park_isam.h"
#include "ocslam/models/relative_pose_model.h"
#include "ocslam/output/replay_files.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/replay/evaluation.h"
#include "ocslam/replay/map_initial_guess.h"
#include "ocslam/replay/replay_engine.h"
#include "ocslam/sim/simulator.h"
#include "test_support.h"
namespace ocslam {
namespace {

core::Recording circle(int loops, std::uint64_t seed) {
  sim::CircleScenario sc;
  sc.loops = loops;
  return sim::simulate(sc, seed);
}

TEST(IsamLike, ZeroNoiseRecordingGivesTheTruth) {
  sim::CircleScenario sc;
  sc.loops = 1;
  sc.noise = false;
  const core::Recording rec = sim::simulate(sc, 3);
  batch::IsamLikeOptions io = everyStep(50);
  batch::IsamLike est({}, io);
  double worst = 0;
  replay::replay(rec, est, [&](int k, const estimators::SlamState& s) {
    worst = std::max(worst, (s.robot().head<2>() - rec.truth[k].head<2>()).norm());
    worst = std::max(worst, std::abs(core::wrapAngle(s.robot()(2) - rec.truth[k](2))));
  });
  EXPECT_LT(worst, 1e-6);
  for (int slot = 0; slot < est.state().landmarkCount(); ++slot)
    EXPECT_LT((est.state().landmark(slot) - rec.truth_landmarks.at(est.state().idAt(slot))).norm(),
              1e-6);
  EXPECT_EQ(est.isamCounters().batch_steps, static_cast<int>(rec.steps.size() - 1) / 50);
}

TEST(IsamLike, EstimateAtStepKIgnoresLaterData) {
  const core::Recording full = circle(1, 7);
  const core::Recording other = circle(1, 8);
  // Cut after step k, or everything after k replaced by another seed's data (k = 100 is a
  // re-solve step, the others are not).
  for (int k : {40, 100, 173}) {
    core::Recording cut = full;
    cut.steps.resize(k + 1);
    cut.truth.resize(k + 1);
    core::Recording spliced = full;
    for (std::size_t i = k + 1; i < spliced.steps.size(); ++i) spliced.steps[i] = other.steps[i];
    auto run_to = [k](const core::Recording& rec) {
      batch::IsamLike est({});
      std::vector<core::Pose2> poses;
      std::vector<Eigen::Matrix3d> covs;
      replay::replay(rec, est, [&](int step, const estimators::SlamState& s) {
        if (step <= k) poses.push_back(s.robot());
        if (step <= k) covs.push_back(s.robotCov());
      });
      return std::make_pair(poses, covs);
    };
    const auto a = run_to(cut), b = run_to(full), c = run_to(spliced);
    ASSERT_EQ(a.first.size(), static_cast<std::size_t>(k + 1));
    ASSERT_EQ(b.first.size(), a.first.size());
    ASSERT_EQ(c.first.size(), a.first.size());
    // Bit-identical (nothing later was used), also against the full recording, whose length
    // sizes the variables' storage differently (SuiteSparse's workspaces are aligned alike
    // whatever the heap's history: batch/sparse_sqrt_information.cpp).
    int differing = 0;
    for (int i = 0; i <= k; ++i)
      differing += a.first[i] != b.first[i] || a.first[i] != c.first[i] ||
                   a.second[i] != b.second[i] || a.second[i] != c.second[i];
    EXPECT_EQ(differing, 0) << "k = " << k;
  }
}

TEST(IsamLike, ResolvesEveryNSteps) {
  core::Recording rec = circle(1, 2);
  rec.steps.resize(150);
  rec.truth.resize(150);
  for (int n : {1, 37, 100}) {  // 149 re-solves, 4, 1
    batch::IsamLikeOptions io = everyStep(n);
    batch::IsamLike est({}, io);
    const replay::ReplayResult r = replay::replay(rec, est);
    const int last = static_cast<int>(rec.steps.size()) - 1;
    std::vector<int> expected;
    for (int k = n; k <= last; k += n) expected.push_back(k);
    EXPECT_EQ(est.isamCounters().batch_steps_at, expected) << "N = " << n;
    EXPECT_GT(r.counters.updates, 0);
    EXPECT_EQ(est.isamCounters().covariance_failures, 0);
    EXPECT_EQ(est.isamCounters().unconverged_solves, 0);
  }
}

TEST(IsamLike, OdometryOnlyStepsDoNotCountTowardsTheBatchPeriod) {
  // By default (count_informative_steps) only steps that added a measurement row count towards
  // batch_every; max_period bounds the gap whatever the count. Steps 40-119 of the circle lose
  // their observations: with N = 30 the batch steps fall 30 informative steps apart, i.e. at 31
  // (the count reaches 30 at the propagation after step 30's observations), then 30 steps
  // later counting only 0-39 and 120 on, and with max_period = 50 also 50 steps after the last.
  core::Recording rec = circle(1, 31);
  rec.steps.resize(200);
  rec.truth.resize(200);
  for (int k = 40; k < 120; ++k) rec.steps[k].observations.clear();
  std::vector<int> informative;  // steps whose observations the smoother used
  for (int k = 0; k < 200; ++k)
    if (!rec.steps[k].observations.empty()) informative.push_back(k);
  auto expected = [&](int n, int max_period) {
    std::vector<int> at;
    int counted = 0, last = 0;
    for (int k = 1; k < 200; ++k) {  // the propagation to pose k counts step k - 1
      counted += std::binary_search(informative.begin(), informative.end(), k - 1) ? 1 : 0;
      if (counted >= n || k - last >= max_period) {
        at.push_back(k);
        counted = 0;
        last = k;
      }
    }
    return at;
  };
  for (int max_period : {1000, 50}) {
    batch::IsamLikeOptions io;
    io.batch_every = 30;
    io.max_period = max_period;
    batch::IsamLike est({}, io);
    replay::replay(rec, est);
    EXPECT_EQ(est.isamCounters().batch_steps_at, expected(30, max_period)) << max_period;
    EXPECT_EQ(est.isamCounters().unconverged_solves, 0);
    // Fewer batch steps than counting every step (199 / 30 = 6).
    if (max_period == 1000) {
      EXPECT_LT(est.isamCounters().batch_steps, 6);
    }
  }
}

TEST(IsamLike, ChordIterationsReachTheSameBatchMap) {
  // relinearize_step = 0 refactorises at every Gauss-Newton iteration; the default reuses the
  // factor once a step is below 1e-3. Both must end every batch step at the same optimum (to
  // 1e-6, the batch steps' accuracy), the default with fewer factorisations.
  core::Recording rec = circle(2, 32);
  rec.steps.resize(201);
  rec.truth.resize(201);
  rec.steps.back().observations.clear();
  batch::IsamLikeOptions chord = everyStep(), refactor = everyStep();
  refactor.relinearize_step = 0.0;
  batch::IsamLike a({}, chord), b({}, refactor);
  replay::replay(rec, a);
  replay::replay(rec, b);
  ASSERT_EQ(a.isamCounters().batch_steps_at.back(), 200);
  EXPECT_GT(a.isamCounters().chord_iterations, 0);
  EXPECT_EQ(b.isamCounters().chord_iterations, 0);
  const auto factorizations = [](const batch::IsamLikeCounters& c) {
    return c.gauss_newton_iterations - c.chord_iterations;
  };
  EXPECT_LT(factorizations(a.isamCounters()), factorizations(b.isamCounters()));
  EXPECT_LT((a.state().robot() - b.state().robot()).norm(), 1e-6);
  for (int slot = 0; slot < a.state().landmarkCount(); ++slot)
    EXPECT_LT((a.state().landmark(slot) - b.state().landmark(slot)).norm(), 1e-6) << slot;
}

TEST(IsamLike, FullResolveEveryStepMatchesTheBatchSolutionOfThePrefix) {
  // With N = 1 the newest pose after each re-solve is the MAP estimate of the prefix; the
  // observations of that step then only move it by the window solve, so compare at a step right
  // after a propagation by cutting the recording there (its last step has no observations).
  core::Recording rec = circle(1, 4);
  rec.steps.resize(120);
  rec.truth.resize(120);
  rec.steps.back().observations.clear();
  batch::IsamLikeOptions io = everyStep(1);
  // The QR factor: the marginals then agree to 1e-6. With the default Cholesky of J^T J the
  // stiff lateral sigma's rounding leaves them 1.3e-3 apart (relative; measured), which the
  // next test bounds.
  io.factorization = batch::IsamFactorization::kQr;
  batch::IsamLike est({}, io);
  replay::replay(rec, est);
  // A second smoother with a different period ends with a full re-solve at the same step
  // (119 = 7 * 17): the two must agree on the newest pose (same optimum of the same problem).
  io.batch_every = 17;
  batch::IsamLike other({}, io);
  replay::replay(rec, other);
  EXPECT_LT((est.state().robot() - other.state().robot()).norm(), 1e-5);
  EXPECT_LT((est.state().robotCov() - other.state().robotCov()).norm(),
            1e-6 * est.state().robotCov().norm());
}

// Cut at pose 100 (a re-solve step) with no observations there: the state is then the
// re-solve's, which must be the batch MAP solution of the same data (ocslam-map's solver,
// independently initialised by dead reckoning) with its ceres::Covariance marginals, to
// `marginal_tolerance` (relative).
void afterAResolveTheStateIsTheBatchMap(batch::IsamFactorization factorization,
                                        double marginal_tolerance) {
  core::Recording rec = circle(1, 6);
  rec.steps.resize(101);
  rec.truth.resize(101);
  rec.steps.back().observations.clear();
  batch::IsamLikeOptions io = everyStep();
  io.factorization = factorization;
  batch::IsamLike est({}, io);
  replay::replay(rec, est);
  ASSERT_EQ(est.isamCounters().batch_steps_at, std::vector<int>{100});
  batch::MapOptions mo;
  mo.init = batch::Initialization::kDeadReckoning;
  mo.compute_covariance = true;
  // Ceres' own stopping rules tightened: at its defaults (1e-12) LM stops ~1e-5 m short (the
  // smoother's Gauss-Newton, halving a step that raises the cost, no longer hands this batch
  // step to Ceres).
  mo.function_tolerance = mo.gradient_tolerance = mo.parameter_tolerance = 1e-16;
  const batch::MapResult map = replay::solveMapFromGuesses(rec, mo);
  ASSERT_TRUE(map.summary.usable);
  const estimators::SlamState& s = est.state();
  EXPECT_LT((s.robot() - map.poses.back().x).norm(), 1e-6);
  const Eigen::Matrix3d P_map = map.pose_covariances.back();
  EXPECT_LT((Eigen::Matrix3d(s.robotCov()) - P_map).norm(), marginal_tolerance * P_map.norm());
  ASSERT_EQ(s.landmarkCount(), static_cast<int>(map.landmarks.size()));
  for (int slot = 0; slot < s.landmarkCount(); ++slot) {
    const int id = s.idAt(slot);
    EXPECT_LT((s.landmark(slot) - map.landmarks.at(id)).norm(), 1e-6) << "landmark " << id;
    const Eigen::Matrix2d C = map.landmark_covariances.at(id);
    EXPECT_LT((Eigen::Matrix2d(s.landmarkCov(slot)) - C).norm(), marginal_tolerance * C.norm())
        << id;
  }
}

TEST(IsamLike, AfterAResolveTheEstimateAndMarginalsAreTheBatchMapOnes) {
  // The QR factor of J: marginals within 1e-4 of ceres::Covariance's (its own QR at a point
  // 1e-7 away, which the stiff lateral sigma's 1e6 weights make visible at that level).
  afterAResolveTheStateIsTheBatchMap(batch::IsamFactorization::kQr, 1e-4);
}

TEST(IsamLike, WithTheDefaultCholeskyTheMarginalsAreWithinItsDocumentedRounding) {
  // The default (IsamFactorization::kCholesky, iSAM 1.6's batch factorisation): the same
  // estimate; the marginals carry the normal equations' rounding of the stiff lateral sigma,
  // measured at most 1.7e-4 relative here (docs/estimators.md): bound 1e-3.
  ASSERT_EQ(batch::IsamLikeOptions{}.factorization, batch::IsamFactorization::kCholesky);
  afterAResolveTheStateIsTheBatchMap(batch::IsamFactorization::kCholesky, 1e-3);
}

TEST(IsamLike, AfterEveryBatchStepTheEstimateIsTheBatchMap) {
  // Batch steps at 25, 50, 75, 100: at each, the newest pose and every landmark must be the
  // batch MAP of the same prefix (ocslam-map's Ceres solve from dead reckoning), to 1e-6.
  const core::Recording full = circle(1, 9);
  batch::IsamLikeOptions io = everyStep(25);
  for (int k : {25, 50, 75, 100}) {
    core::Recording rec = full;
    rec.steps.resize(k + 1);
    rec.truth.resize(k + 1);
    rec.steps.back().observations.clear();  // the batch step runs before step k's observations
    batch::IsamLike est({}, io);
    replay::replay(rec, est);
    ASSERT_EQ(est.isamCounters().batch_steps_at.back(), k);
    EXPECT_EQ(est.isamCounters().ceres_fallbacks, 0);
    batch::MapOptions mo;
    mo.init = batch::Initialization::kDeadReckoning;
    // Ceres' own stopping rules tightened: at its defaults (1e-12) LM stops ~1e-5 m short.
    mo.function_tolerance = mo.gradient_tolerance = mo.parameter_tolerance = 1e-16;
    const batch::MapResult map = replay::solveMapFromGuesses(rec, mo);
    ASSERT_TRUE(map.summary.usable);
    const estimators::SlamState& s = est.state();
    // 1e-6 at the first three; at k = 100 the two solvers' rounding floors (the stiff lateral
    // sigma) leave up to 3e-6 m between them (measured 2.9e-6): 5e-6 there.
    const double tol = k < 100 ? 1e-6 : 5e-6;
    EXPECT_LT((s.robot() - map.poses.back().x).norm(), tol) << "k = " << k;
    for (int slot = 0; slot < s.landmarkCount(); ++slot)
      EXPECT_LT((s.landmark(slot) - map.landmarks.at(s.idAt(slot))).norm(), tol) << "k = " << k;
  }
}

TEST(IsamLike, StoppingOnTheContractionEstimateKeepsTheBatchMapAndSavesIterations) {
  // The accuracy rule (IsamLikeOptions::accuracy) stops Gauss-Newton once two successive steps
  // put the estimate within 1e-7 of the optimum. Against iterating until the step itself is
  // below step_tolerance (accuracy = 0), it must need fewer iterations over a recording with
  // loop closures, and leave the newest pose and every landmark within 1e-6 of that solution
  // after the last batch step.
  core::Recording rec = circle(2, 21);
  const int k = 200;
  rec.steps.resize(k + 1);
  rec.truth.resize(k + 1);
  rec.steps.back().observations.clear();  // the state right after the batch step at k
  batch::IsamLikeOptions fast = everyStep(), tight = everyStep();
  tight.accuracy = 0.0;
  batch::IsamLike a({}, fast), b({}, tight);
  replay::replay(rec, a);
  replay::replay(rec, b);
  ASSERT_EQ(a.isamCounters().batch_steps_at.back(), k);
  EXPECT_EQ(a.isamCounters().unconverged_solves, 0);
  EXPECT_EQ(b.isamCounters().unconverged_solves, 0);
  EXPECT_LT(a.isamCounters().gauss_newton_iterations, b.isamCounters().gauss_newton_iterations);
  EXPECT_LT((a.state().robot() - b.state().robot()).norm(), 1e-6);
  ASSERT_EQ(a.state().landmarkCount(), b.state().landmarkCount());
  for (int slot = 0; slot < a.state().landmarkCount(); ++slot)
    EXPECT_LT((a.state().landmark(slot) - b.state().landmark(slot)).norm(), 1e-6) << slot;
}

TEST(IsamLike, CholeskyOfTheNormalEquationsGivesTheQrFactorsEstimate) {
  // With a full-rank odometry covariance (no stiff direction) the batch steps factorise J^T J
  // by Cholesky (IsamFactorization::kAuto); the estimate and the marginals must be the QR
  // path's. The circle's unicycle odometry, re-expressed as relative poses with a 3-D noise
  // (the last step's control is never applied).
  core::Recording rec = circle(1, 23);
  const auto unicycle = rec.motion;
  rec.motion = std::make_shared<models::RelativePoseModel>();
  for (std::size_t i = 0; i + 1 < rec.steps.size(); ++i) {
    core::Step& s = rec.steps[i];
    const core::BodyIncrement inc = unicycle->increment(s.control, rec.steps[i + 1].t - s.t);
    s.control = Eigen::Vector3d(inc.d(0), inc.d(1), inc.dphi);
    s.Q = Eigen::Vector3d(0.02 * 0.02, 0.01 * 0.01, 0.005 * 0.005).asDiagonal();
  }
  rec.steps.back().control = Eigen::Vector3d::Zero();
  rec.steps.back().Q = Eigen::Matrix3d::Identity();
  const int k = 150;
  rec.steps.resize(k + 1);
  rec.truth.resize(k + 1);
  batch::IsamLikeOptions qr;
  qr.factorization = batch::IsamFactorization::kQr;
  batch::IsamLike a({}), b({}, qr);
  replay::replay(rec, a);
  replay::replay(rec, b);
  // Every iteration factorises by Cholesky, except the chord iterations (relinearize_step),
  // which reuse the last factor.
  EXPECT_EQ(a.isamCounters().cholesky_factorizations,
            a.isamCounters().gauss_newton_iterations - a.isamCounters().chord_iterations);
  EXPECT_GT(a.isamCounters().cholesky_factorizations, 0);
  EXPECT_EQ(b.isamCounters().cholesky_factorizations, 0);
  EXPECT_LT((a.state().robot() - b.state().robot()).norm(), 1e-6);
  ASSERT_EQ(a.state().landmarkCount(), b.state().landmarkCount());
  for (int slot = 0; slot < a.state().landmarkCount(); ++slot)
    EXPECT_LT((a.state().landmark(slot) - b.state().landmark(slot)).norm(), 1e-6) << slot;
  EXPECT_LT((a.state().cov() - b.state().cov()).norm(), 1e-6 * b.state().cov().norm());
}

TEST(IsamLike, WorkCountersAndTheCpuSplitReachTheReplayReportAndItsJson) {
  const core::Recording rec = circle(1, 22);
  const replay::EstimatorRun run = replay::runAndScore(rec, "isam-like", {});
  ASSERT_EQ(run.failure_step, -1) << run.failure_reason;
  batch::IsamLike est({});
  replay::replay(rec, est);
  // The estimator's counters, by the names and in the order the JSON and -v show them
  // (docs/outputs.md).
  const std::vector<std::string> names = {"batch_steps",
                                          "fill_batch_steps",
                                          "gauss_newton_iterations",
                                          "chord_iterations",
                                          "backtracks",
                                          "floor_stops",
                                          "cholesky_factorizations",
                                          "ceres_fallbacks",
                                          "unconverged_solves",
                                          "covariance_failures",
                                          "givens_rows",
                                          "back_substitutions",
                                          "max_tail",
                                          "max_nonzeros",
                                          "batch_cpu_s",
                                          "covariance_cpu_s"};
  const eval::WorkReport& work = run.report.work;
  ASSERT_EQ(work.counters.size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(work.counters[i].first, names[i]);
  std::map<std::string, double> c(work.counters.begin(), work.counters.end());
  EXPECT_EQ(c["batch_steps"], est.isamCounters().batch_steps);  // the work is deterministic
  // The typed CPU split: the smoother's own timed parts are its counters', and this recording
  // has known correspondences, so no association time.
  ASSERT_TRUE(work.cpu_split.has_value());
  EXPECT_EQ(work.cpu_split->estimator.batch_s, c["batch_cpu_s"]);
  EXPECT_EQ(work.cpu_split->estimator.covariance_s, c["covariance_cpu_s"]);
  EXPECT_EQ(work.cpu_split->association_s, 0.0);
  // The timed parts lie inside the estimator's CPU time, which lies inside the thread CPU time
  // of the call that ran it, measured here by the test around a second, identical run.
  const double t0 = core::threadCpuSeconds();
  const replay::EstimatorRun again = replay::runAndScore(rec, "isam-like", {});
  const double call_cpu = core::threadCpuSeconds() - t0;
  ASSERT_TRUE(again.report.work.cpu_split.has_value());
  const estimators::CpuSplit& timed = again.report.work.cpu_split->estimator;
  EXPECT_GT(timed.batch_s, 0.0);  // the circle has batch steps
  EXPECT_LE(timed.batch_s + timed.covariance_s, again.report.work.cpu_time_s);
  EXPECT_LE(again.report.work.cpu_time_s, call_cpu);
  // The JSON: the estimator's counters, then the split's two.
  const nlohmann::json j = output::estimatorJson(run.report);
  ASSERT_TRUE(j.contains("counters"));
  EXPECT_EQ(j["counters"].size(), names.size() + 2);
  EXPECT_EQ(j["counters"]["batch_steps"].get<double>(), est.isamCounters().batch_steps);
  EXPECT_GT(j["counters"]["givens_rows"].get<double>(), 0.0);
  EXPECT_EQ(j["counters"]["association_cpu_s"].get<double>(), 0.0);
  EXPECT_EQ(j["counters"]["incremental_cpu_s"].get<double>(), work.cpu_split->incremental_s);
  // The filters have none, and their JSON no such object.
  const replay::EstimatorRun ekf = replay::runAndScore(rec, "std-ekf", {});
  EXPECT_TRUE(ekf.report.work.counters.empty());
  EXPECT_FALSE(ekf.report.work.cpu_split.has_value());
  EXPECT_FALSE(output::estimatorJson(ekf.report).contains("counters"));
}

TEST(IsamLike, BetweenBatchStepsTheEstimateIsCloseToAFreshBatchSolve) {
  // Documented tolerance (docs/estimators.md): between batch steps the old rows keep their
  // linearisation point, so the estimate differs from a fresh batch solve of the same data by
  // the linearisation error of up to N steps (k = 60, 85: no batch step yet; 140: 40 after
  // one, with the loop closing in between). On this simulated circle (20 landmarks) measured at
  // most 0.77 m in position, 0.059 rad in heading and 0.93 m per landmark at k = 140 (0.14 m,
  // 0.012 rad, 0.16 m before the first batch step); with N = 1 the same cuts are within 5e-5 m.
  // Bounds: 1 m, 0.1 rad, 1 m (docs/estimators.md).
  const core::Recording full = circle(1, 12);
  for (int k : {60, 85, 140}) {
    core::Recording rec = full;
    rec.steps.resize(k + 1);
    rec.truth.resize(k + 1);
    batch::IsamLike est({});
    replay::replay(rec, est);
    batch::MapOptions mo;
    mo.init = batch::Initialization::kDeadReckoning;
    const batch::MapResult map = replay::solveMapFromGuesses(rec, mo);
    ASSERT_TRUE(map.summary.usable);
    const estimators::SlamState& s = est.state();
    EXPECT_LT((s.robot().head<2>() - map.poses.back().x.head<2>()).norm(), 1.0) << k;
    EXPECT_LT(std::abs(core::wrapAngle(s.robot()(2) - map.poses.back().x(2))), 0.1) << k;
    for (int slot = 0; slot < s.landmarkCount(); ++slot)
      EXPECT_LT((s.landmark(slot) - map.landmarks.at(s.idAt(slot))).norm(), 1.0) << k;
  }
}

TEST(IsamLike, KnownLandmarksAreNotPriorsUnlessAsked) {
  // The filters do not use KNOWN positions (they only choose the landmarks to score and anchor
  // the MAP reference), so by default the smoother does not either: the same estimate with and
  // without KNOWN lines. With use_known_priors it uses them, and lands elsewhere.
  sim::IndoorScenario sc;
  sc.loops = 1;
  const core::Recording with_known = sim::simulate(sc, 1);
  ASSERT_FALSE(with_known.known.empty());
  core::Recording without_known = with_known;
  without_known.known.clear();
  auto finalPose = [](const core::Recording& rec, const batch::IsamLikeOptions& io) {
    batch::IsamLike est({}, io);
    replay::replay(rec, est);
    return Eigen::Vector3d(est.state().robot());
  };
  batch::IsamLikeOptions plain;
  // The same problem: equal up to the solve's rounding floor (about 1e-9 m, docs/estimators.md).
  EXPECT_LT((finalPose(with_known, plain) - finalPose(without_known, plain)).norm(), 1e-7);
  batch::IsamLikeOptions priors;
  priors.use_known_priors = true;
  EXPECT_GT((finalPose(with_known, priors) - finalPose(without_known, priors)).norm(), 1e-4);
}

TEST(IsamLike, StateCovarianceIsTheMarginalRecoveredFromR) {
  // At every step the state's robot covariance (updated by the same rows that enter R) equals
  // the newest pose's marginal recovered from R.
  const core::Recording rec = circle(1, 13);
  batch::IsamLikeOptions io;
  io.batch_every = 40;
  batch::IsamLike est({}, io);
  double worst = 0.0;
  int compared = 0;
  replay::replay(rec, est, [&](int k, const estimators::SlamState& s) {
    if (k == 0) return;
    const Eigen::Matrix3d P = s.robotCov();
    worst = std::max(worst, (est.newestPoseMarginalFromFactor() - P).norm() / P.norm());
    ++compared;
  });
  EXPECT_GT(compared, 100);
  EXPECT_LT(worst, 1e-8);
}

TEST(IsamLike, NeesIsTheFinalEstimatesAndCovarianceIsTheJointMarginal) {
  const core::Recording rec = circle(2, 5);
  const replay::EstimatorRun run = replay::runAndScore(rec, "isam-like", {});
  ASSERT_EQ(run.failure_step, -1) << run.failure_reason;
  const eval::ErrorSummary s = eval::summarizeRun(run.errors);
  // The last step's pose NEES, computed here from the final estimate, its covariance and the
  // truth: e^T P^-1 e with the heading error wrapped.
  {
    auto final_est = registry::makeEstimator("isam-like", {});
    replay::replay(rec, *final_est);
    Eigen::Vector3d e = final_est->state().robot() - rec.truth.back();
    e(2) = core::wrapAngle(e(2));
    const Eigen::Matrix3d P = final_est->state().robotCov();
    const double nees = e.dot(P.ldlt().solve(e));
    ASSERT_FALSE(run.errors.pose_nees.empty());
    EXPECT_NEAR(run.errors.pose_nees.back(), nees, 1e-9 * std::max(1.0, nees));
  }
  // At least as accurate as the Std-EKF on the same run (the smoother relinearises).
  const replay::EstimatorRun ekf = replay::runAndScore(rec, "std-ekf", {});
  EXPECT_LT(s.robot_position_rmse_m, eval::summarizeRun(ekf.errors).robot_position_rmse_m);
  // The covariance is [newest pose; landmarks]' joint marginal: cross terms present.
  auto est = registry::makeEstimator("isam-like", {});
  replay::replay(rec, *est);
  const Eigen::MatrixXd P = est->state().cov();
  EXPECT_GT(P.block(0, 3, 3, P.cols() - 3).cwiseAbs().maxCoeff(), 0.0);
}

TEST(IsamLike, AllLeavesItOutUnlessNamed) {
  const auto all = registry::parseEstimatorList("all", true);
  EXPECT_EQ(std::find(all.begin(), all.end(), "isam-like"), all.end());
  const auto named = registry::parseEstimatorList("all,isam-like", true);
  EXPECT_EQ(named.back(), "isam-like");
}
}  // namespace

}  // namespace ocslam
