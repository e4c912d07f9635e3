// ocslam-table --compare A,B (docs/cli.md, docs/outputs.md "Paired comparisons",
// docs/statistics.md): runs paired by file and run index (Monte Carlo) or one pair per file
// (replay), failures, the JSON records and the errors; and the per-run CPU time of the
// Monte-Carlo per_run records, kept by --merge (docs/outputs.md).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "ocslam/eval/paired_comparison.h"
#include "test_support.h"

namespace ocslam {
namespace {

using testing::appPath;
using testing::run;
using testing::TempDir;

/// A replay result of one recording with estimators a and b (position RMSE, pose NEES).
nlohmann::json replayResult(const std::string& input, double rmse_a, double rmse_b,
                            bool a_failed = false) {
  nlohmann::json j = {{"input", input}, {"reference", "map"}, {"filters", nlohmann::json::array()}};
  j["filters"].push_back({{"name", "std-ekf"},
                          {"robot_position_rmse_m", rmse_a},
                          {"robot_pose_nees", 3.0 * rmse_a},
                          {"cpu_time_s", 1.0},
                          {"failure", a_failed ? nlohmann::json{{"step", 5}, {"reason", "x"}}
                                               : nlohmann::json(nullptr)}});
  j["filters"].push_back({{"name", "oc-ukf"},
                          {"robot_position_rmse_m", rmse_b},
                          {"robot_pose_nees", 3.0},
                          {"cpu_time_s", 2.0},
                          {"failure", nullptr}});
  return j;
}

nlohmann::json readJson(const std::string& path) {
  return nlohmann::json::parse(testing::readFile(path));
}

/// The pairs of a Monte-Carlo result's per_run records of std-ekf (A) and oc-ukf (B).
void addPairs(const nlohmann::json& mc, const std::string& key,
              std::vector<eval::PairedSample>* out) {
  const nlohmann::json *a = nullptr, *b = nullptr;
  for (const auto& f : mc["filters"]) {
    if (f["name"] == "std-ekf") a = &f["per_run"];
    if (f["name"] == "oc-ukf") b = &f["per_run"];
  }
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->size(), b->size());
  for (std::size_t i = 0; i < a->size(); ++i) {
    const auto& ra = (*a)[i];
    const auto& rb = (*b)[i];
    ASSERT_EQ(ra["run"], rb["run"]);
    eval::PairedSample s;
    s.failed_a = ra["failed"];
    s.failed_b = rb["failed"];
    if (!s.failed_a) s.a = ra[key];
    if (!s.failed_b) s.b = rb[key];
    out->push_back(s);
  }
}

TEST(PairedCompareApp, MonteCarloRunsArePairedByRunAndPooledOverFiles) {
  TempDir dir;
  for (const char* seed : {"1", "2"}) {
    const auto r = run(appPath("ocslam-montecarlo") +
                       " -q --scenario table1 --loops 1 --runs 3 --threads 2 --filters "
                       "std-ekf,oc-ukf --seed " +
                       seed + " --json " + (dir / ("mc" + std::string(seed) + ".json")));
    ASSERT_EQ(r.status, 0) << r.output;
  }
  const auto r = run(appPath("ocslam-table") + " --compare std-ekf,oc-ukf " + (dir / "mc1.json") +
                     " " + (dir / "mc2.json") +
                     " --metric robot_position_rmse_m --metric robot_pose_nees --metric "
                     "robot_pose_nees_log_distance --json " +
                     (dir / "cmp.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("| std-ekf | oc-ukf | robot_pose_nees | 6 |"), std::string::npos)
      << r.output;
  const nlohmann::json cmp = readJson(dir / "cmp.json");
  ASSERT_TRUE(cmp.is_array());
  ASSERT_EQ(cmp.size(), 3u);
  const std::set<std::string> expected_keys = {
      "a",          "b",        "metric",     "n",
      "wins",       "losses",   "ties",       "failed_a",
      "failed_b",   "estimate", "ci_low",     "ci_high",
      "confidence", "sign_p",   "wilcoxon_p", "wilcoxon_method"};
  for (const auto& rec : cmp) {
    std::set<std::string> keys;
    for (const auto& [k, v] : rec.items()) keys.insert(k);
    EXPECT_EQ(keys, expected_keys);
  }
  // The same statistics from the pairs read here: the 3 + 3 runs of the two files.
  const auto mc1 = readJson(dir / "mc1.json"), mc2 = readJson(dir / "mc2.json");
  for (std::size_t m = 0; m < 2; ++m) {
    const std::string key = cmp[m]["metric"];
    std::vector<eval::PairedSample> pairs;
    addPairs(mc1, key, &pairs);
    addPairs(mc2, key, &pairs);
    ASSERT_EQ(pairs.size(), 6u);
    int wins = 0;
    for (const auto& p : pairs) wins += !p.failed_a && !p.failed_b && p.b > p.a;
    const eval::PairedComparison c = eval::comparePaired(pairs);
    EXPECT_EQ(cmp[m]["n"], 6) << key;
    EXPECT_EQ(cmp[m]["wins"], wins) << key;
    EXPECT_EQ(cmp[m]["wins"], c.wins) << key;
    EXPECT_EQ(cmp[m]["losses"], c.losses) << key;
    EXPECT_EQ(cmp[m]["estimate"].get<double>(), c.estimate) << key;
    EXPECT_EQ(cmp[m]["sign_p"].get<double>(), c.sign_p) << key;
    EXPECT_EQ(cmp[m]["wilcoxon_p"].get<double>(), c.wilcoxon_p) << key;
    EXPECT_EQ(cmp[m]["wilcoxon_method"], c.wilcoxon_exact ? "exact" : "normal");
    EXPECT_EQ(cmp[m]["confidence"], 0.95);
  }
  // The log distance is |ln(NEES / 3)|: its estimate is not the NEES one.
  EXPECT_EQ(cmp[2]["n"], 6);
  EXPECT_NE(cmp[2]["estimate"], cmp[1]["estimate"]);

  // A file without one of the estimators is refused, naming it.
  const auto only = run(appPath("ocslam-montecarlo") +
                        " -q --scenario table1 --loops 1 --runs 2 --filters std-ekf --json " +
                        (dir / "only.json"));
  ASSERT_EQ(only.status, 0) << only.output;
  const auto bad = run(appPath("ocslam-table") + " --compare std-ekf,oc-ukf " + (dir / "mc1.json") +
                       " " + (dir / "only.json"));
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find(dir / "only.json"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("expected estimator 'oc-ukf'"), std::string::npos) << bad.output;
}

TEST(PairedCompareApp, ReplayResultsAreOnePairPerFileAndAFailedRunLoses) {
  TempDir dir;
  // d = B - A: 1, 2, 3 and a failed A (-inf). Walsh averages: -inf x4, 1 1.5 2 2 2.5 3;
  // the median is (1 + 1.5) / 2 and n = 4 is too few for a bounded 95 % interval.
  testing::writeFile(dir / "r1.json", replayResult("/d/rec1.clog", 1, 2).dump());
  testing::writeFile(dir / "r2.json", replayResult("/d/rec2.clog", 1, 3).dump());
  testing::writeFile(dir / "r3.json", replayResult("/d/rec3.clog", 1, 4).dump());
  testing::writeFile(dir / "r4.json", replayResult("/d/rec4.clog", 9, 0, true).dump());
  const std::string files = (dir / "r1.json") + " " + (dir / "r2.json") + " " + (dir / "r3.json") +
                            " " + (dir / "r4.json");
  auto r = run(appPath("ocslam-table") + " --compare std-ekf,oc-ukf " + files + " --json " +
               (dir / "cmp.json") + " --out " + (dir / "cmp.md"));
  ASSERT_EQ(r.status, 0) << r.output;
  nlohmann::json cmp = readJson(dir / "cmp.json");
  ASSERT_EQ(cmp.size(), 1u);
  EXPECT_EQ(cmp[0]["metric"], "robot_position_rmse_m");
  EXPECT_EQ(cmp[0]["n"], 4);
  EXPECT_EQ(cmp[0]["wins"], 3);
  EXPECT_EQ(cmp[0]["losses"], 1);
  EXPECT_EQ(cmp[0]["failed_a"], 1);
  EXPECT_EQ(cmp[0]["failed_b"], 0);
  EXPECT_DOUBLE_EQ(cmp[0]["estimate"].get<double>(), 1.25);
  EXPECT_EQ(cmp[0]["ci_low"], "-inf");
  EXPECT_EQ(cmp[0]["ci_high"], "inf");
  const std::string table = testing::readFile(dir / "cmp.md");
  EXPECT_NE(table.find("| 4 | 3/1/0 | 1/0 | 1.25 [-inf, inf] |"), std::string::npos) << table;

  // Swapped: B fails, the estimate and bounds change sign.
  r = run(appPath("ocslam-table") + " --compare oc-ukf,std-ekf " + files + " --json " +
          (dir / "swapped.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  cmp = readJson(dir / "swapped.json");
  EXPECT_EQ(cmp[0]["wins"], 1);
  EXPECT_EQ(cmp[0]["failed_b"], 1);
  EXPECT_DOUBLE_EQ(cmp[0]["estimate"].get<double>(), -1.25);

  // The same recording twice is one recording, refused; another robot of it is another pair.
  auto robot = replayResult("/d/rec1.clog", 1, 2);
  robot["robot"] = 2;
  testing::writeFile(dir / "r1-robot2.json", robot.dump());
  r = run(appPath("ocslam-table") + " --compare std-ekf,oc-ukf " + files + " " +
          (dir / "r1-robot2.json") + " --json " + (dir / "five.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(readJson(dir / "five.json")[0]["n"], 5);
  r = run(appPath("ocslam-table") + " --compare std-ekf,oc-ukf " + files + " " + (dir / "r1.json"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("expected each recording once"), std::string::npos) << r.output;
}

TEST(PairedCompareApp, BadInputsAndUsageExitTwoNamingTheFileAndWriteNothing) {
  TempDir dir;
  testing::writeFile(dir / "r1.json", replayResult("/d/rec1.clog", 1, 2).dump());
  testing::writeFile(dir / "bad.json", "{\n  \"input\": \"x\",\n  \"filters\": [1,\n}\n");
  auto no_nees = replayResult("/d/rec2.clog", 1, 2);
  no_nees["filters"][1].erase("robot_pose_nees");
  testing::writeFile(dir / "no-nees.json", no_nees.dump());
  const std::string table = appPath("ocslam-table");
  const std::string out = " --json " + (dir / "cmp.json");
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases = {
      {" --compare std-ekf,fej-ekf " + (dir / "r1.json"),
       dir / "r1.json: expected estimator 'fej-ekf' (the file has: std-ekf, oc-ukf)"},
      {" --compare std-ekf,oc-ukf " + (dir / "r1.json") + " " + (dir / "bad.json"),
       dir / "bad.json:4:"},
      {" --compare std-ekf,oc-ukf --metric robot_pose_nees " + (dir / "no-nees.json"),
       dir / "no-nees.json: oc-ukf: expected \"robot_pose_nees\" to be a number"},
      {" --compare std-ekf,oc-ukf --metric landmark_position_rmse_m " + (dir / "r1.json"),
       "expected \"landmark_position_rmse_m\""},
      {" --compare std-ekf,oc-ukf --merge " + (dir / "r1.json"), "exclusive"},
      {" --compare std-ekf " + (dir / "r1.json"), "--compare must be"},
      {" --compare std-ekf,std-ekf " + (dir / "r1.json"), "--compare must be"},
      {" --compare std-ekf,oc-ukf --confidence 1 " + (dir / "r1.json"), "--confidence"},
      {" --compare std-ekf,oc-ukf --table-format csv " + (dir / "r1.json"), "--compare"},
      {" --metric robot_pose_nees " + (dir / "r1.json"), "--compare"},
  };
  for (const Case& c : cases) {
    const auto r = run(table + c.args + out);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "cmp.json")) << c.args;
  }
  // Monte-Carlo and replay results cannot be mixed.
  const auto mc = run(appPath("ocslam-montecarlo") +
                      " -q --scenario table1 --loops 1 --runs 1 --filters std-ekf,oc-ukf --json " +
                      (dir / "mc.json"));
  ASSERT_EQ(mc.status, 0) << mc.output;
  const auto r =
      run(table + " --compare std-ekf,oc-ukf " + (dir / "mc.json") + " " + (dir / "r1.json") + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find(dir / "r1.json: expected a Monte-Carlo result"), std::string::npos)
      << r.output;
}

TEST(PairedCompareApp, HelpListsTheCompareOptions) {
  const auto r = run(appPath("ocslam-table") + " --help");
  ASSERT_EQ(r.status, 0);
  for (const char* o : {"--compare", "--metric", "--confidence", "robot_pose_nees_log_distance"})
    EXPECT_NE(r.output.find(o), std::string::npos) << o;
}

TEST(PerRunCpuTime, MonteCarloRecordsEachRunsCpuTimeAndMergeKeepsIt) {
  TempDir dir;
  const std::string base = appPath("ocslam-montecarlo") +
                           " -q --scenario table1 --loops 1 --runs 4 --seed 3 "
                           "--filters std-ekf,oc-ukf --threads 1";
  auto r = run(base + " --json " + (dir / "whole.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  for (const auto& f : readJson(dir / "whole.json")["filters"]) {
    double sum = 0;
    for (const auto& rec : f["per_run"]) {
      ASSERT_TRUE(rec["cpu_time_s"].is_number()) << rec;
      EXPECT_GT(rec["cpu_time_s"].get<double>(), 0.0);
      sum += rec["cpu_time_s"].get<double>();
    }
    EXPECT_NEAR(sum, f["cpu_time_s"].get<double>(), 1e-9 * sum);  // the total is their sum
  }
  for (const char* k : {"1", "2"}) {
    r = run(base + " --shard " + k + "/2 --partial " + (dir / ("p" + std::string(k) + ".json")));
    ASSERT_EQ(r.status, 0) << r.output;
  }
  r = run(appPath("ocslam-table") + " -q --merge " + (dir / "p1.json") + " " + (dir / "p2.json") +
          " --json " + (dir / "merged.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto merged = readJson(dir / "merged.json");
  const auto p1 = readJson(dir / "p1.json"), p2 = readJson(dir / "p2.json");
  for (std::size_t e = 0; e < merged["filters"].size(); ++e) {
    const auto& runs = merged["filters"][e]["per_run"];
    ASSERT_EQ(runs.size(), 4u);
    for (int i = 0; i < 4; ++i) {
      const auto& part = i < 2 ? p1 : p2;
      EXPECT_EQ(runs[i]["cpu_time_s"], part["filters"][e]["per_run"][i % 2]["cpu_time_s"]) << i;
    }
  }
  // A partial written before per-run CPU times were recorded still merges (null times).
  auto old = p1;
  for (auto& f : old["filters"])
    for (auto& rec : f["per_run"]) rec.erase("cpu_time_s");
  testing::writeFile(dir / "old.json", old.dump());
  r = run(appPath("ocslam-table") + " -q --merge " + (dir / "old.json") + " " + (dir / "p2.json") +
          " --json " + (dir / "merged-old.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(
      readJson(dir / "merged-old.json")["filters"][0]["per_run"][0]["cpu_time_s"].is_null());
  // A negative one is refused.
  old["filters"][0]["per_run"][0]["cpu_time_s"] = -1.0;
  testing::writeFile(dir / "neg.json", old.dump());
  r = run(appPath("ocslam-table") + " -q --merge " + (dir / "neg.json") + " " + (dir / "p2.json"));
  EXPECT_EQ(r.status, 2) << r.output;
}

}  // namespace
}  // namespace ocslam
