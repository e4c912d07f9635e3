// App-level tests of ocslam-replay and ocslam-montecarlo: the JSON they write, CSV outputs,
// determinism, and what bad input and bad usage do (exit 2, a file:line message, no output).

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "ocslam/io/corner_log.h"
#include "ocslam/sim/simulator.h"
#include "test_recordings.h"
#include "test_support.h"

namespace ocslam {
namespace {

using testing::appPath;
using testing::run;
using testing::TempDir;

TEST(ReplayApp, WritesTheDocumentedJsonAndCsv) {
  TempDir dir;
  const std::string in = smallRecording(dir);
  const auto r = run(appPath("ocslam-replay") + " -q --input " + in + " --filters all --json " +
                     (dir / "out.json") + " --out-dir " + (dir / "csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("Robot pose NEES"), std::string::npos);
  const auto j = nlohmann::json::parse(testing::readFile(dir / "out.json"));
  EXPECT_EQ(j["poses"], 252);  // round(2 pi / (0.025 x 1)) + 1
  EXPECT_EQ(j["reference"], "truth");
  ASSERT_EQ(j["filters"].size(), 7u);  // every estimator, ideal-ekf included (TRUTH lines)
  for (const auto& f : j["filters"]) {
    for (const char* key : {"robot_position_rmse_m", "robot_heading_rmse_rad", "robot_pose_nees",
                            "landmark_position_rmse_m", "landmark_position_nees", "cpu_time_s"})
      EXPECT_TRUE(f[key].is_number()) << f["name"] << " " << key;
    EXPECT_EQ(f["final_pose"].size(), 3u);
    EXPECT_GT(f["robot_position_rmse_m"].get<double>(), 0.0);
    const std::string csv =
        testing::readFile(dir / ("csv/" + f["name"].get<std::string>() + ".csv"));
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 253) << f["name"];  // header + poses
  }
}

TEST(ReplayApp, BadInputExitsTwoWithFileAndLineAndWritesNothing) {
  TempDir dir;
  const std::string bad = dir / "bad.clog";
  testing::writeFile(bad,
                     "FORMAT corner-log 1\nSTART 0 0 0 0 0.1 0.1 0.1\nODOM 0 0.1 0 0.1 0.1\n"
                     "CORNER 0 1 nan 0.1 0.1 0.1\n");
  const auto r = run(appPath("ocslam-replay") + " --input " + bad + " --json " + (dir / "o.json"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find(bad + ":4:"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "o.json"));
  // Nothing else was left in the folder either (no temporary files).
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()),
                          std::filesystem::directory_iterator()),
            1);
}

TEST(ReplayApp, RefusesToOverwriteItsInputAndRejectsBadUsage) {
  TempDir dir;
  const std::string in = smallRecording(dir);
  const std::string before = testing::readFile(in);
  auto r = run(appPath("ocslam-replay") + " -q --input " + in + " --filters std-ekf --json " + in);
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(testing::readFile(in), before);
  r = run(appPath("ocslam-replay") + " --input " + in + " --filters no-such-filter");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("unknown estimator"), std::string::npos);
  r = run(appPath("ocslam-replay") + " --bogus");
  EXPECT_EQ(r.status, 2);
  r = run(appPath("ocslam-replay") + " --help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("--reference"), std::string::npos);
}

TEST(MonteCarloApp, SameSeedSameJsonWhateverTheThreadCount) {
  TempDir dir;
  const std::string base = appPath("ocslam-montecarlo") +
                           " -q --scenario table1 --loops 1 --runs 3 --seed 5 "
                           "--filters std-ekf,oc-ukf --json ";
  auto a = run(base + (dir / "a.json") + " --threads 1 -o " + (dir / "curves"));
  auto b = run(base + (dir / "b.json") + " --threads 2");
  ASSERT_EQ(a.status, 0) << a.output;
  ASSERT_EQ(b.status, 0) << b.output;
  auto ja = nlohmann::json::parse(testing::readFile(dir / "a.json"));
  auto jb = nlohmann::json::parse(testing::readFile(dir / "b.json"));
  for (auto* j : {&ja, &jb}) {
    j->erase("wall_time_s");
    j->erase("threads");
    for (auto& f : (*j)["filters"]) {
      f.erase("cpu_time_s");
      f.erase("cpu_time_per_run_s");
      for (auto& r : f["per_run"]) r.erase("cpu_time_s");  // measured, not deterministic
    }
  }
  EXPECT_EQ(ja, jb);
  EXPECT_EQ(ja["runs"], 3);
  EXPECT_TRUE(std::filesystem::exists(dir / "curves/oc-ukf_curves.csv"));
  const auto bad = run(appPath("ocslam-montecarlo") + " --scenario nope");
  EXPECT_EQ(bad.status, 2);
}

TEST(ObservabilityApp, ReportsTheNullspaceOfEachEstimator) {
  TempDir dir;
  const std::string in = smallRecording(dir);
  const auto r = run(appPath("ocslam-observability") + " --input " + in +
                     " --filters ideal-ekf,std-ekf,oc-ukf,std-ukf --out " + (dir / "obs.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string csv = testing::readFile(dir / "obs.csv");
  // step,estimator,nullspace_dim,...: the last step of each estimator.
  EXPECT_NE(csv.find(",ideal-ekf,3,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",std-ekf,2,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",oc-ukf,3,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",std-ukf,0,"), std::string::npos) << csv;
}

TEST(ObservabilityApp, StepsJsonAndTheAngleToTheTrueNullspace) {
  TempDir dir;
  const std::string in = smallRecording(dir);
  const auto r = run(appPath("ocslam-observability") + " --input " + in +
                     " --filters ideal-ekf,std-ekf,oc-ekf,isam-like --steps 20,120 --json " +
                     (dir / "obs.json") + " --out " + (dir / "obs.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("isam-like logs no Jacobians"), std::string::npos) << r.output;
  const auto j = nlohmann::json::parse(testing::readFile(dir / "obs.json"));
  ASSERT_EQ(j["rows"].size(), 6u);  // 3 estimators x 2 steps; isam-like skipped
  for (const auto& row : j["rows"]) {
    const std::string name = row["estimator"];
    SCOPED_TRACE(name + " step " + std::to_string(row["step"].get<int>()));
    EXPECT_TRUE(row["step"] == 20 || row["step"] == 120);
    const double weakest = row["weakest3_angle_to_true_rad"];
    if (name == "ideal-ekf") {
      // Jacobians at the truth: its nullspace is the true one.
      EXPECT_EQ(row["nullspace_dim"], 3);
      EXPECT_LT(row["angle_to_true_rad"].get<double>(), 1e-6);
    } else if (name == "std-ekf") {
      EXPECT_EQ(row["nullspace_dim"], 2);
      EXPECT_TRUE(row["angle_to_true_rad"].is_null());
      EXPECT_GT(weakest, 1e-3);
    } else {
      EXPECT_EQ(row["nullspace_dim"], 3);  // OC-EKF: at its own linearisation points
      EXPECT_GT(weakest, 1e-3);
    }
    EXPECT_LT(row["smallest_relative_singular_values"][0].get<double>(), 1e-12);
  }
  const auto bad = run(appPath("ocslam-observability") + " --input " + in + " --steps 5,x");
  EXPECT_EQ(bad.status, 2);
  const auto beyond = run(appPath("ocslam-observability") + " --input " + in + " --steps 9999");
  EXPECT_EQ(beyond.status, 2);
}

}  // namespace
}  // namespace ocslam
