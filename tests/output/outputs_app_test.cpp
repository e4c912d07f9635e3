// Results that travel (docs/outputs.md, docs/sharding.md): exact sums, sharded Monte-Carlo
// studies merged into exactly the unsharded numbers, TUM / pose2d trajectories (the yaw
// quaternion), ocslam-table's aggregation and formats, and the --plot policy.
// This file holds the app-tier cases (tests/README.md); the topic's other tiers are in
// outputs_test.cpp.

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

nlohmann::json withoutMeasuredTimes(nlohmann::json j) {
  j.erase("wall_time_s");
  j.erase("threads");
  for (auto& f : j["filters"]) {
    f.erase("cpu_time_s");
    f.erase("cpu_time_per_run_s");
    for (auto& r : f["per_run"]) r.erase("cpu_time_s");  // measured, not deterministic
  }
  return j;
}

// The table without its heading (wall time) and CPU line: what must match exactly.
std::string tableBody(const std::string& out) {
  std::istringstream in(out);
  std::string line, body;
  while (std::getline(in, line))
    if (line.rfind("Robot", 0) == 0 || line.rfind("Landmark", 0) == 0 ||
        line.rfind("Outliers", 0) == 0 || line.rfind("Numerical", 0) == 0)
      body += line + "\n";
  return body;
}

TEST(ShardedMonteCarlo, MergedPartialsPrintExactlyTheUnshardedStudy) {
  TempDir dir;
  const std::string base = appPath("ocslam-montecarlo") +
                           " --scenario table1 --loops 1 --runs 7 --seed 11 "
                           "--filters std-ekf,oc-ekf,oc-ukf --threads 1";
  const auto whole =
      run(base + " --json " + (dir / "whole.json") + " --out-dir " + (dir / "whole"));
  ASSERT_EQ(whole.status, 0) << whole.output;
  std::string partials;
  for (int k = 1; k <= 3; ++k) {
    const std::string p = dir / ("part" + std::to_string(k) + ".json");
    const auto r = run(base + " -q --shard " + std::to_string(k) + "/3 --partial " + p);
    ASSERT_EQ(r.status, 0) << r.output;
    partials = p + " " + partials;  // merge order does not matter
  }
  const auto merged = run(appPath("ocslam-table") + " --merge " + partials + " --json " +
                          (dir / "merged.json") + " --out-dir " + (dir / "merged"));
  ASSERT_EQ(merged.status, 0) << merged.output;

  const auto jw = nlohmann::json::parse(testing::readFile(dir / "whole.json"));
  const auto jm = nlohmann::json::parse(testing::readFile(dir / "merged.json"));
  EXPECT_EQ(withoutMeasuredTimes(jw), withoutMeasuredTimes(jm));  // every number, bit for bit
  EXPECT_EQ(jm["runs"], 7);
  for (const auto& f : jm["filters"]) {  // the per-run records and quantiles merge exactly too
    ASSERT_EQ(f["per_run"].size(), 7u);
    for (int i = 0; i < 7; ++i) EXPECT_EQ(f["per_run"][i]["run"], i);
    EXPECT_TRUE(f["median"].is_object() && f["consistency"].is_object());
  }
  ASSERT_FALSE(tableBody(whole.output).empty());
  EXPECT_EQ(tableBody(whole.output), tableBody(merged.output));
  for (const char* e : {"std-ekf", "oc-ekf", "oc-ukf"})
    for (const char* kind : {"_curves.csv", "_runs.csv"}) {  // per-step curves, per-run records
      const std::string f = std::string("/") + e + kind;
      ASSERT_FALSE(testing::readFile(dir / ("whole" + f)).empty()) << f;
      EXPECT_EQ(testing::readFile(dir / ("whole" + f)), testing::readFile(dir / ("merged" + f)))
          << f;
    }

  // Overlapping, incomplete and foreign partials are refused with the file named.
  const std::string p1 = dir / "part1.json", p2 = dir / "part2.json", p3 = dir / "part3.json";
  auto r = run(appPath("ocslam-table") + " --merge " + p1 + " " + p2 + " " + p2 + " " + p3);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("covered twice"), std::string::npos) << r.output;
  r = run(appPath("ocslam-table") + " --merge " + p1 + " " + p3);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("missing"), std::string::npos) << r.output;
  const auto other = run(appPath("ocslam-montecarlo") +
                         " -q --scenario table1 --loops 1 --runs 7 --seed 12 "
                         "--filters std-ekf,oc-ekf,oc-ukf --shard 2/3 --partial " +
                         (dir / "other.json"));
  ASSERT_EQ(other.status, 0) << other.output;
  r = run(appPath("ocslam-table") + " --merge " + p1 + " " + (dir / "other.json") + " " + p3);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("same study"), std::string::npos) << r.output;
  // Damaged partials: a field of the wrong type, a truncated file.
  auto damaged = nlohmann::json::parse(testing::readFile(p2));
  damaged["study"]["runs"] = "seven";
  testing::writeFile(dir / "damaged.json", damaged.dump());
  r = run(appPath("ocslam-table") + " --merge " + p1 + " " + (dir / "damaged.json") + " " + p3);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("damaged.json: expected study.runs"), std::string::npos) << r.output;
  damaged = nlohmann::json::parse(testing::readFile(p2));
  damaged["filters"][0]["accumulator"]["sums"]["pose_nees"][3] = {"x"};
  testing::writeFile(dir / "damaged.json", damaged.dump());
  r = run(appPath("ocslam-table") + " --merge " + p1 + " " + (dir / "damaged.json") + " " + p3);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("sums.pose_nees[3]"), std::string::npos) << r.output;
  damaged["version"] = "1";
  testing::writeFile(dir / "damaged.json", damaged.dump());
  r = run(appPath("ocslam-table") + " --merge " + p1 + " " + (dir / "damaged.json") + " " + p3);
  EXPECT_EQ(r.status, 2) << r.output;
  const std::string text = testing::readFile(p2);
  testing::writeFile(dir / "damaged.json", text.substr(0, text.size() / 2));
  r = run(appPath("ocslam-table") + " --merge " + p1 + " " + (dir / "damaged.json") + " " + p3);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("damaged.json:1: expected JSON"), std::string::npos) << r.output;
  r = run(appPath("ocslam-table") + " " + p1);  // a partial is not a result
  EXPECT_EQ(r.status, 2);
  r = run(base + " --shard 4/3 --partial " + (dir / "x.json"));
  EXPECT_EQ(r.status, 2);
  r = run(base + " --shard 1/3");  // nowhere to write the partial
  EXPECT_EQ(r.status, 2);
}

TEST(TumTrajectory, ReplayWritesTumAndPose2dThatReadBack) {
  TempDir dir;
  sim::CircleScenario sc;
  sc.loops = 1;
  const std::string in = dir / "small.clog";
  io::writeCornerLog(sim::simulate(sc, 4), in);
  const auto r = run(appPath("ocslam-replay") + " -q --input " + in +
                     " --filters oc-ekf --out-dir " + (dir / "csv") + " --tum " + (dir / "tum"));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto tum = output::readTum(dir / "tum/oc-ekf.tum");
  const auto ref = output::readTum(dir / "tum/reference.tum");
  ASSERT_EQ(tum.size(), 252u);
  ASSERT_EQ(ref.size(), 252u);
  // Against the CSV of the same run: same times, positions and (through the quaternion) yaws.
  std::istringstream csv(testing::readFile(dir / "csv/oc-ekf.csv"));
  std::string line;
  std::getline(csv, line);
  for (std::size_t k = 0; k < tum.size(); ++k) {
    ASSERT_TRUE(std::getline(csv, line));
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    EXPECT_EQ(tum[k].t, v[1]);
    EXPECT_EQ(tum[k].x(0), v[2]);
    EXPECT_EQ(tum[k].x(1), v[3]);
    EXPECT_NEAR(core::wrapAngle(tum[k].x(2) - v[4]), 0.0, 1e-14);
    EXPECT_NEAR(core::wrapAngle(ref[k].x(2) - v[13]), 0.0, 1e-14);  // ref_phi
  }
  // pose2d: t x y phi and the full symmetric covariance.
  std::istringstream p2(testing::readFile(dir / "tum/oc-ekf.pose2d"));
  std::getline(p2, line);
  EXPECT_EQ(line[0], '#');
  std::getline(p2, line);
  std::istringstream ps(line);
  std::vector<double> v((std::istream_iterator<double>(ps)), std::istream_iterator<double>());
  ASSERT_EQ(v.size(), 13u);
  EXPECT_EQ(v[5], v[7]);   // P_xy = P_yx
  EXPECT_EQ(v[6], v[10]);  // P_xphi = P_phix
  EXPECT_GT(v[4], 0.0);
  EXPECT_TRUE(std::filesystem::exists(dir / "csv/oc-ekf_landmarks.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "csv/reference_landmarks.csv"));
}

TEST(ResultTable, AppReadsReplayAndMonteCarloResultsAndReportsBadFiles) {
  TempDir dir;
  testing::writeFile(dir / "a.json", replayResult("vp.txt", 1.0, 0.5).dump());
  testing::writeFile(dir / "b.json", replayResult("vp.txt", 3.0, 0.5).dump());
  const auto mc =
      run(appPath("ocslam-montecarlo") +
          " -q --loops 1 --runs 2 --filters std-ekf --threads 1 --json " + (dir / "mc.json"));
  ASSERT_EQ(mc.status, 0) << mc.output;
  auto r = run(appPath("ocslam-table") + " " + (dir / "a.json") + " " + (dir / "b.json") + " " +
               (dir / "mc.json") + " --table-format csv --out " + (dir / "t.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string csv = testing::readFile(dir / "t.csv");
  EXPECT_NE(csv.find("vp.txt,map,std-ekf,2,0,0,2,1.4142135623730951,2,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("table1,truth,std-ekf,2,"), std::string::npos) << csv;  // its two runs
  for (const char* f : {"md", "latex", "json"}) {
    r = run(appPath("ocslam-table") + " " + (dir / "a.json") + " --table-format " + f);
    EXPECT_EQ(r.status, 0) << f << r.output;
  }
  testing::writeFile(dir / "bad.json", "{\n  \"input\": \"x\",\n  \"filters\": [1,\n}\n");
  r = run(appPath("ocslam-table") + " " + (dir / "a.json") + " " + (dir / "bad.json") + " --out " +
          (dir / "t2.csv"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find(dir / "bad.json:4:"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "t2.csv"));
  r = run(appPath("ocslam-table") + " " + (dir / "a.json") + " --table-format xml");
  EXPECT_EQ(r.status, 2);
  r = run(appPath("ocslam-table") + " " + (dir / "a.json") + " --out " + (dir / "a.json"));
  EXPECT_NE(r.status, 0);  // never overwrites an input
}

std::vector<std::string> pngs(const std::string& dir) {
  std::vector<std::string> out;
  if (!std::filesystem::exists(dir)) return out;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".png" && std::filesystem::file_size(e.path()) > 1000)
      out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Plots, ScriptsDrawEveryFigureOfATinyResult) {
  if (app::plotPython().empty()) GTEST_SKIP() << "no python3 with matplotlib";
  TempDir dir;
  sim::CircleScenario sc;
  sc.loops = 1;
  const std::string in = dir / "small.clog";
  io::writeCornerLog(sim::simulate(sc, 4), in);
  auto r = run(appPath("ocslam-replay") + " -q --input " + in + " --filters std-ekf --plot " +
               (dir / "replay"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(pngs(dir / "replay"),
            (std::vector<std::string>{"replay_axis_errors_std-ekf.png", "replay_nees.png",
                                      "replay_position_error.png", "replay_trajectory.png"}));
  r = run(appPath("ocslam-montecarlo") +
          " -q --loops 1 --runs 2 --filters std-ekf --threads 1 --plot " + (dir / "mc"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(pngs(dir / "mc"), (std::vector<std::string>{"mc_landmarks.png", "mc_nees.png",
                                                        "mc_per_run.png", "mc_rmse.png"}));
  // The script reports a bad CSV with file and line (exit 2 from the script -> 1 from the app).
  testing::writeFile(dir / "replay/std-ekf.csv", "step,t,x\n0,zero,1\n");
  r = run(app::plotPython() + " " + testing::sourceDir() + "/tools/plot_ocslam.py replay --csv " +
          (dir / "replay") + " --out " + (dir / "o") + " std-ekf");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("std-ekf.csv:2:"), std::string::npos) << r.output;
}

TEST(Plots, MissingToolsAreANoteAndAFailingScriptIsAFailure) {
  TempDir dir;
  sim::CircleScenario sc;
  sc.loops = 1;
  const std::string in = dir / "small.clog";
  io::writeCornerLog(sim::simulate(sc, 4), in);
  const std::string cmd = appPath("ocslam-replay") + " -q --input " + in +
                          " --filters std-ekf --json " + (dir / "r.json") + " --plot " +
                          (dir / "p");
  std::filesystem::create_directories(dir / "empty");
  auto r = run("OCSLAM_TOOLS_DIR=" + (dir / "empty") + " " + cmd);
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("note: no plots"), std::string::npos) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "r.json"));
  if (app::plotPython().empty()) GTEST_SKIP() << "no python3 with matplotlib";
  std::filesystem::create_directories(dir / "failing");
  testing::writeFile(dir / "failing/plot_ocslam.py", "import sys\nsys.exit(3)\n");
  std::filesystem::remove(dir / "r.json");
  r = run("OCSLAM_TOOLS_DIR=" + (dir / "failing") + " " + cmd);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("plotting failed"), std::string::npos) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "r.json"));  // the results are still written
}
}  // namespace

}  // namespace ocslam
