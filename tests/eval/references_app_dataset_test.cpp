// References the estimators are scored against: GPS interpolation and gaps, MAP trajectories,
// and the Table III / IV style replays of the real datasets on excerpts cut at run time.
// This file holds the app and dataset-tier cases (tests/README.md); the topic's other tiers are in
// references_test.cpp.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "ocslam/eval/reference.h"
#include "ocslam/eval/truth_metrics.h"
#include "ocslam/models/range_bearing_model.h"
#include "ocslam/models/unicycle_model.h"
#include "test_support.h"
namespace ocslam {
namespace {

TEST(RealDatasetReplay, VictoriaParkRawExcerptAgainstGps) {
  if (!testing::datasetAvailable("victoria_park_raw/vp_laser_trees.txt")) GTEST_SKIP();
  testing::TempDir dir;
  const auto r = testing::run(testing::appPath("ocslam-replay") + " -q --input " +
                              testing::datasetsDir() + "/victoria_park_raw --max-poses 400 " +
                              "--filters oc-ekf,oc-ukf --json " + (dir / "vp.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = nlohmann::json::parse(testing::readFile(dir / "vp.json"));
  EXPECT_EQ(j["reference"], "gps");
  EXPECT_EQ(j["format"], "victoria-raw");
  for (const auto& f : j["filters"]) {
    EXPECT_TRUE(f["robot_heading_rmse_rad"].is_null());  // GPS gives positions only
    const double rmse = f["robot_position_rmse_m"];
    EXPECT_GT(rmse, 0.0);
    EXPECT_LT(rmse, 10.0) << f["name"];  // the first 400 frames (~90 s) stay close to GPS
    // The deterministic values of this excerpt (1.29247 m and 1.29719 m when measured); 1 mm
    // leaves room for another compiler's rounding, not for a change of the estimates.
    const double expected = f["name"] == "oc-ekf" ? 1.29247 : 1.29719;
    EXPECT_NEAR(rmse, expected, 1e-3) << f["name"];
    EXPECT_GT(f["landmarks_mapped"].get<int>(), 10);
    EXPECT_LT(f["landmarks_mapped"].get<int>(), 200);  // clutter does not flood the map
    EXPECT_GT(f["association"]["matched"].get<int>(), 1000);
  }
}

TEST(RealDatasetReplay, VictoriaParkGraphExcerptAgainstItsMapReference) {
  if (!testing::datasetAvailable("victoria_park_isam/victoria_park.txt")) GTEST_SKIP();
  testing::TempDir dir;
  const std::string in = testing::datasetsDir() + "/victoria_park_isam/victoria_park.txt";
  auto r = testing::run(testing::appPath("ocslam-map") + " --input " + in +
                        " --max-poses 500 --out " + (dir / "ref.txt"));
  ASSERT_EQ(r.status, 0) << r.output;
  r = testing::run(testing::appPath("ocslam-replay") + " -q --input " + in +
                   " --max-poses 500 --reference " + (dir / "ref.txt") +
                   " --filters std-ekf,oc-ekf,oc-ukf --json " + (dir / "out.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = nlohmann::json::parse(testing::readFile(dir / "out.json"));
  EXPECT_EQ(j["reference"], "map");
  EXPECT_EQ(j["poses"], 500);
  for (const auto& f : j["filters"]) {
    EXPECT_TRUE(f["robot_pose_nees"].is_number());
    EXPECT_TRUE(f["landmark_position_rmse_m"].is_number());
    EXPECT_LT(f["robot_position_rmse_m"].get<double>(), 5.0) << f["name"];
  }
}

TEST(RealDatasetReplay, MrclamExcerptAgainstVicon) {
  if (!testing::datasetAvailable("mrclam7/Barcodes.dat")) GTEST_SKIP();
  testing::TempDir dir;
  const auto r = testing::run(testing::appPath("ocslam-replay") + " -q --input " +
                              testing::datasetsDir() + "/mrclam7 --max-poses 3000 " +
                              "--filters ideal-ekf,oc-ukf --json " + (dir / "m.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = nlohmann::json::parse(testing::readFile(dir / "m.json"));
  EXPECT_EQ(j["reference"], "truth");
  for (const auto& f : j["filters"]) {
    EXPECT_TRUE(f["robot_pose_nees"].is_number());
    EXPECT_LT(f["robot_position_rmse_m"].get<double>(), 2.0) << f["name"];
  }
}
}  // namespace

}  // namespace ocslam
