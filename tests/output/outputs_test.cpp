// Results that travel (docs/outputs.md, docs/sharding.md): exact sums, sharded Monte-Carlo
// studies merged into exactly the unsharded numbers, TUM / pose2d trajectories (the yaw
// quaternion), ocslam-table's aggregation and formats, and the --plot policy.
// This file holds the unit-tier cases (tests/README.md); the topic's other tiers are in
// outputs_app_test.cpp.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iterator>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "ocslam/app/plot.h"
#include "ocslam/core/angles.h"
#include "ocslam/core/input_error.h"
#include "ocslam/eval/exact_sum.h"
#include "ocslam/eval/truth_metrics.h"
#include "ocslam/io/corner_log.h"
#include "ocslam/output/accumulator_json.h"
#include "ocslam/output/monte_carlo_partial.h"
#include "ocslam/output/result_table.h"
#include "ocslam/output/trajectory_files.h"
#include "ocslam/replay/monte_carlo.h"
#include "ocslam/sim/simulator.h"
#include "outputs_fixtures.h"
#include "test_support.h"
namespace ocslam {
namespace {

// Numbers over 40 orders of magnitude, both signs: naive sums of them depend on the order.
std::vector<double> awkwardNumbers(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> mant(-1.0, 1.0);
  std::uniform_int_distribution<int> expo(-20, 20);
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(std::ldexp(mant(rng), 3 * expo(rng)));
  return v;
}

TEST(ExactSum, IsExactAndIndependentOfOrderAndGrouping) {
  eval::ExactSum s;
  for (double x : {1e16, 1.0, -1e16}) s.add(x);
  EXPECT_EQ(s.value(), 1.0);  // a naive sum gives 0
  eval::ExactSum t;
  for (double x : {0.1, 0.2, 0.3, -0.6}) t.add(x);
  // The exact sum of these four doubles, rounded once (a naive sum gives 1.1e-16).
  EXPECT_EQ(t.value(), 2.7755575615628914e-17);

  std::vector<double> v = awkwardNumbers(2000, 7);
  eval::ExactSum forward, backward, merged, parts[3];
  for (double x : v) forward.add(x);
  for (auto it = v.rbegin(); it != v.rend(); ++it) backward.add(*it);
  for (std::size_t i = 0; i < v.size(); ++i) parts[(i * 7) % 3].add(v[i]);
  for (auto& p : parts) merged.add(p);
  double naive_fwd = 0, naive_bwd = 0;
  for (double x : v) naive_fwd += x;
  for (auto it = v.rbegin(); it != v.rend(); ++it) naive_bwd += *it;
  ASSERT_NE(naive_fwd, naive_bwd);  // the data really is order-sensitive
  EXPECT_EQ(forward.value(), backward.value());
  EXPECT_EQ(forward.value(), merged.value());
  const auto back = eval::ExactSum::fromParts(merged.partials(), 0, false);
  EXPECT_EQ(back.value(), forward.value());

  eval::ExactSum inf;
  inf.add(1.0);
  inf.add(HUGE_VAL);
  EXPECT_EQ(inf.value(), HUGE_VAL);
  inf.add(-HUGE_VAL);
  EXPECT_TRUE(std::isnan(inf.value()));
}

eval::PerStepErrors randomRun(std::mt19937_64& rng, std::size_t n) {
  std::exponential_distribution<double> e(1.0);
  eval::PerStepErrors r;
  for (std::size_t k = 0; k < n; ++k) {
    r.valid.push_back(1);
    r.position_sq.push_back(e(rng) * 1e-3);
    r.heading_sq.push_back(e(rng) * 1e-5);
    r.pose_nees.push_back(e(rng) * 3);
    r.position_var.push_back(e(rng) * 1e-3);
    r.heading_var.push_back(e(rng) * 1e-5);
    const int c = k % 5 == 0 ? 0 : 1 + static_cast<int>(k % 3);
    r.landmark_count.push_back(c);
    r.landmark_sq.push_back(c ? e(rng) * 1e-2 : 0.0);
    r.landmark_nees.push_back(c ? e(rng) * 2 : 0.0);
  }
  return r;
}

TEST(MonteCarloAccumulator, MergedShardsAndJsonRoundTripGiveTheSameBits) {
  std::mt19937_64 rng(3);
  std::vector<eval::PerStepErrors> runs;
  for (int i = 0; i < 9; ++i) runs.push_back(randomRun(rng, 40));
  eval::MonteCarloAccumulator all, a, b, merged;
  for (const auto& r : runs) all.add(r);
  for (int i = 0; i < 9; ++i) (i < 4 ? a : b).add(runs[i]);
  // Through JSON text, as partial files do.
  const auto ja = nlohmann::json::parse(output::accumulatorJson(a).dump());
  const auto jb = nlohmann::json::parse(output::accumulatorJson(b).dump());
  merged.merge(output::accumulatorFromJson(jb));  // any order
  merged.merge(output::accumulatorFromJson(ja));
  EXPECT_EQ(merged.runs(), 9);
  EXPECT_EQ(merged.positionRmse(), all.positionRmse());
  EXPECT_EQ(merged.headingRmse(), all.headingRmse());
  EXPECT_EQ(merged.poseNees(), all.poseNees());
  EXPECT_EQ(merged.landmarkRmse(), all.landmarkRmse());
  EXPECT_EQ(merged.landmarkNees(), all.landmarkNees());
  EXPECT_EQ(merged.positionSigma(), all.positionSigma());
  EXPECT_EQ(merged.headingSigma(), all.headingSigma());
  const auto s1 = merged.summary(), s2 = all.summary();
  EXPECT_EQ(s1.robot_position_rmse_m, s2.robot_position_rmse_m);
  EXPECT_EQ(s1.landmark_position_nees, s2.landmark_position_nees);
  EXPECT_EQ(s1.robot_position_sigma_m, s2.robot_position_sigma_m);
  EXPECT_EQ(s1.robot_heading_sigma_rad, s2.robot_heading_sigma_rad);
  EXPECT_GT(s1.robot_heading_sigma_rad, 0.0);

  auto bad = output::accumulatorJson(a);
  bad["landmark_runs"].erase(0);
  EXPECT_THROW(output::accumulatorFromJson(bad), std::invalid_argument);
  auto no_variances = output::accumulatorJson(a);  // an accumulator of before the predicted sigmas
  no_variances["sums"].erase("heading_var");
  EXPECT_THROW(output::accumulatorFromJson(no_variances), std::invalid_argument);
  eval::PerStepErrors unscored_variances = randomRun(rng, 40);
  unscored_variances.position_var.clear();
  EXPECT_THROW(merged.add(unscored_variances), std::invalid_argument);
  eval::MonteCarloAccumulator shorter;
  shorter.add(randomRun(rng, 39));
  EXPECT_THROW(merged.merge(shorter), std::invalid_argument);
}

TEST(Shards, ParseAndTileTheRunsInOrder) {
  EXPECT_EQ(replay::parseShard("3/8").index, 3);
  EXPECT_EQ(replay::parseShard("3/8").count, 8);
  for (const char* bad : {"0/4", "5/4", "1/0", "2", "a/b", "1/4x", "/4", "-1/4", "1/-4"})
    EXPECT_THROW(replay::parseShard(bad), std::invalid_argument) << bad;
  for (int m : {1, 5, 7, 50, 1000})
    for (int n : {1, 2, 3, 7, 16}) {
      int next = 0;
      for (int k = 1; k <= n; ++k) {
        const auto [first, last] = replay::shardRuns(m, {k, n});
        EXPECT_EQ(first, next) << m << " " << k << "/" << n;
        EXPECT_LE(last - first, (m + n - 1) / n);
        EXPECT_GE(last - first, m / n);
        next = last;
      }
      EXPECT_EQ(next, m);
    }
}

TEST(TumTrajectory, YawQuaternionRoundTrips) {
  for (int i = -400; i <= 400; ++i) {
    const double phi = i * core::kPi / 400.0 * 1.5;  // beyond +-pi too
    const Eigen::Vector2d q = output::yawQuaternion(phi);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    EXPECT_GE(q(1), 0.0);
    EXPECT_NEAR(core::wrapAngle(output::quaternionYaw(q(0), q(1)) - phi), 0.0, 1e-14) << phi;
    EXPECT_NEAR(core::wrapAngle(output::quaternionYaw(-q(0), -q(1)) - phi), 0.0, 1e-14);  // -q
  }
  // A quarter turn: (qz, qw) = (sin 45, cos 45).
  EXPECT_NEAR(output::yawQuaternion(core::kPi / 2)(0), std::sqrt(0.5), 2e-16);
}

TEST(ResultTable, MeanAndSampleStdOverRunsPerDatasetAndEstimator) {
  const std::vector<std::pair<std::string, nlohmann::json>> results = {
      {"a.json", replayResult("/data/vp/victoria_park.txt", 1.0, 0.5)},
      {"b.json", replayResult("/data/vp/victoria_park.txt", 2.0, 0.7, false)},
      {"c.json", replayResult("/data/vp/victoria_park.txt", 4.0, 0.9)},
      {"d.json", replayResult("/data/intel/", 3.0, 0.25)},
  };
  const output::ResultTable t = output::aggregateResults(results);
  ASSERT_EQ(t.rows.size(), 4u);
  EXPECT_EQ(t.rows[0].dataset, "victoria_park.txt");
  EXPECT_EQ(t.rows[0].estimator, "std-ekf");
  EXPECT_EQ(t.rows[0].runs, 3);
  const output::MetricStats& s = t.rows[0].metrics[0];  // position RMSE of 1, 2, 4
  EXPECT_EQ(s.n, 3);
  EXPECT_DOUBLE_EQ(s.mean, 7.0 / 3);
  EXPECT_NEAR(s.std, std::sqrt((16.0 / 9 + 1.0 / 9 + 25.0 / 9) / 2), 1e-15);
  const output::MetricStats& u = t.rows[1].metrics[0];  // oc-ukf: b unscored (null) is left out
  EXPECT_EQ(t.rows[1].runs, 3);
  EXPECT_EQ(u.n, 2);
  EXPECT_DOUBLE_EQ(u.mean, 0.7);
  EXPECT_EQ(t.rows[1].metrics[1].n, 0);   // heading never given
  EXPECT_EQ(t.rows[2].dataset, "intel");  // a folder input: its name
  EXPECT_EQ(t.rows[2].metrics[0].n, 1);

  const std::string md = output::formatMarkdown(t);
  EXPECT_DOUBLE_EQ(s.median, 2.0);
  EXPECT_NE(
      md.find(
          "| victoria_park.txt | map | std-ekf | 3 | 0 | 0 | 2.3333 ± 1.5275 (median 2.0000) |"),
      std::string::npos)
      << md;
  EXPECT_NE(md.find("| intel | map | std-ekf | 1 | 0 | 0 | 3.0000 |"), std::string::npos) << md;
  const std::string csv = output::formatCsv(t);
  EXPECT_EQ(
      csv.substr(0, csv.find('\n')),
      "dataset,reference,estimator,runs,failed,diverged,robot_position_rmse_m_mean,"
      "robot_position_rmse_m_std,robot_position_rmse_m_median,robot_heading_rmse_rad_mean,"
      "robot_heading_rmse_rad_std,robot_heading_rmse_rad_median,robot_pose_nees_mean,"
      "robot_pose_nees_std,robot_pose_nees_median,landmark_position_rmse_m_mean,"
      "landmark_position_rmse_m_std,landmark_position_rmse_m_median,landmark_position_nees_mean,"
      "landmark_position_nees_std,landmark_position_nees_median,cpu_time_s_mean,cpu_time_s_std,"
      "cpu_time_s_median");
  const std::string tex = output::formatLatex(t);
  EXPECT_NE(tex.find("victoria\\_park.txt & map & std-ekf & 3 & 0 & 0 & $2.3333 \\pm 1.5275$"),
            std::string::npos)
      << tex;
  const nlohmann::json j = output::toJson(t);
  EXPECT_EQ(j["rows"][1]["robot_position_rmse_m"]["n"], 2);
  EXPECT_TRUE(j["rows"][2]["robot_position_rmse_m"]["std"].is_null());

  EXPECT_THROW(output::aggregateResults({{"x.json", nlohmann::json{{"foo", 1}}}}),
               core::InputError);
}

// A Monte-Carlo result is aggregated over its per_run records: two 3-run studies are six runs,
// with the failed run out of every metric and the diverged one counted and kept.
TEST(ResultTable, MonteCarloResultsAggregateTheirPerRunRecords) {
  const auto study = [](std::vector<double> nees, int failed_at, int diverged_at) {
    nlohmann::json f = {
        {"name", "fej-ekf"}, {"cpu_time_per_run_s", 0.5}, {"per_run", nlohmann::json::array()}};
    for (std::size_t i = 0; i < nees.size(); ++i) {
      nlohmann::json r = {{"run", i},
                          {"failed", static_cast<int>(i) == failed_at},
                          {"diverged", static_cast<int>(i) == diverged_at}};
      if (static_cast<int>(i) != failed_at) {
        r["robot_pose_nees"] = nees[i];
        r["robot_position_rmse_m"] = 0.1 * nees[i];
      }
      f["per_run"].push_back(r);
    }
    return nlohmann::json{{"scenario", "table1"}, {"reference", "truth"}, {"filters", {f}}};
  };
  const output::ResultTable t = output::aggregateResults(
      {{"a.json", study({3.0, 2.0, 1239.0}, -1, 2)}, {"b.json", study({4.0, 99.0, 5.0}, 1, -1)}});
  ASSERT_EQ(t.rows.size(), 1u);
  const output::ResultRow& r = t.rows[0];
  EXPECT_EQ(r.runs, 6);
  EXPECT_EQ(r.failed, 1);
  EXPECT_EQ(r.diverged, 1);
  const output::MetricStats& nees = r.metrics[2];  // 3, 2, 1239, 4, 5 (99 failed)
  EXPECT_EQ(nees.n, 5);
  EXPECT_DOUBLE_EQ(nees.mean, (3.0 + 2.0 + 1239.0 + 4.0 + 5.0) / 5);
  EXPECT_DOUBLE_EQ(nees.median, 4.0);
  EXPECT_EQ(r.metrics[5].n, 5);  // the study's CPU time per run, once per scored run
  EXPECT_DOUBLE_EQ(r.metrics[5].mean, 0.5);
  const std::string md = output::formatMarkdown(t);
  EXPECT_NE(md.find("| table1 | truth | fej-ekf | 6 | 1 | 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("(median 4.0000)"), std::string::npos) << md;
  nlohmann::json bad = study({1.0}, -1, -1);
  bad["filters"][0]["per_run"][0].erase("failed");
  EXPECT_THROW(output::aggregateResults({{"c.json", bad}}), core::InputError);
}
}  // namespace

}  // namespace ocslam
