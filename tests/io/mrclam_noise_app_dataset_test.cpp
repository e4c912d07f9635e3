// The MRCLAM noise fit (io::fitMrclamNoise, docs/datasets.md "MRCLAM noise calibration"): on a
// small folder written here with known noise it recovers the noise exactly, rejecting the
// planted outliers and the windows with Vicon gaps; it never reads the excluded robot's truth;
// on mrclam7 it gives plausible values that differ per excluded robot; and the apps record the
// values they used in their JSON (--mrclam-noise).
// This file holds the app and dataset-tier cases (tests/README.md); the topic's other tiers are in
// mrclam_noise_app_test.cpp, mrclam_noise_dataset_test.cpp, mrclam_noise_test.cpp.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "mrclam_noise_fixtures.h"
#include "ocslam/core/angles.h"
#include "ocslam/core/input_error.h"
#include "ocslam/io/mrclam.h"
#include "test_support.h"
namespace ocslam {
namespace {

// On the real folders the apps record what they used: mrclam7 robot 3's leave-one-out fit, and
// on mrclam1 (no Vicon) the fixed defaults.
TEST(MrclamNoiseApp, RealFoldersRecordTheNoiseInTheJson) {
  SKIP_WITHOUT("mrclam7");
  TempDir dir;
  const std::string src = datasetsDir() + "/mrclam7";
  const auto r = testing::run(testing::appPath("ocslam-replay") + " -i " + src +
                              " --robot 3 --odometry-scale auto --mrclam-noise auto "
                              "--max-poses 500 -f std-ekf --json " +
                              (dir / "r.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  const io::MrclamNoise fit = io::fitMrclamNoise(src, 3, io::fitOdometryScale(src, 3));
  const auto j = nlohmann::json::parse(testing::readFile(dir / "r.json"));
  EXPECT_EQ(j.at("mrclam_noise").at("source"), "leave-one-out");
  EXPECT_EQ(j.at("mrclam_noise").at("robots"), (std::vector<int>{1, 2, 4, 5}));
  EXPECT_DOUBLE_EQ(j.at("mrclam_noise").at("q_w").get<double>(), fit.turn_rate_noise_density);
  EXPECT_DOUBLE_EQ(j.at("mrclam_noise").at("sigma_range").get<double>(), fit.sigma_range);
  EXPECT_EQ(j.at("mrclam_odometry_scale").at("source"), "leave-one-out");
  if (!datasetAvailable("mrclam1")) return;
  const auto m = testing::run(testing::appPath("ocslam-replay") + " -i " + datasetsDir() +
                              "/mrclam1 --mrclam-noise auto --max-poses 500 -f std-ekf --json " +
                              (dir / "m1.json"));
  ASSERT_EQ(m.status, 0) << m.output;
  const auto j1 = nlohmann::json::parse(testing::readFile(dir / "m1.json"));
  EXPECT_EQ(j1.at("mrclam_noise").at("source"), "fixed");
  EXPECT_DOUBLE_EQ(j1.at("mrclam_noise").at("sigma_range").get<double>(),
                   io::MrclamOptions{}.sigma_range);
}
}  // namespace

}  // namespace ocslam
