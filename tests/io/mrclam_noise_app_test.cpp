// The MRCLAM noise fit (io::fitMrclamNoise, docs/datasets.md "MRCLAM noise calibration"): on a
// small folder written here with known noise it recovers the noise exactly, rejecting the
// planted outliers and the windows with Vicon gaps; it never reads the excluded robot's truth;
// on mrclam7 it gives plausible values that differ per excluded robot; and the apps record the
// values they used in their JSON (--mrclam-noise).
// This file holds the app-tier cases (tests/README.md); the topic's other tiers are in
// mrclam_noise_app_dataset_test.cpp, mrclam_noise_dataset_test.cpp, mrclam_noise_test.cpp.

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

// The apps: --mrclam-noise auto fits on the other robots, the JSON of replay and map carries
// the values used, and fixed keeps the defaults.
TEST(MrclamNoiseApp, ReplayAndMapJsonCarryTheNoiseUsed) {
  TempDir dir, out;
  writeCommon(dir.path());
  writeRobot(dir.path(), 1, 11, 40);
  writeRobot(dir.path(), 2, 22);
  const io::MrclamNoise fit = io::fitMrclamNoise(dir.path(), 1, scales(0.8, 0.6));
  const std::string common =
      " -i " + dir.path() + " --robot 1 --odometry-scale 0.8,0.6 --mrclam-noise ";
  for (const std::string app : {"ocslam-replay", "ocslam-map"}) {
    SCOPED_TRACE(app);
    const std::string extra = app == "ocslam-replay" ? " -f std-ekf" : " --out " + (out / "m.ref");
    const auto r =
        testing::run(testing::appPath(app) + common + "auto" + extra + " --json " + (out / "a"));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("MRCLAM noise (auto, fitted on robots 2"), std::string::npos)
        << r.output;
    const auto j = nlohmann::json::parse(testing::readFile(out / "a"));
    const auto& n = j.at("mrclam_noise");
    EXPECT_EQ(n.at("source"), "leave-one-out");
    EXPECT_EQ(n.at("robot"), 1);
    EXPECT_EQ(n.at("robots"), (std::vector<int>{2}));
    EXPECT_DOUBLE_EQ(n.at("q_v").get<double>(), fit.velocity_noise_density);
    EXPECT_DOUBLE_EQ(n.at("q_w").get<double>(), fit.turn_rate_noise_density);
    EXPECT_DOUBLE_EQ(n.at("sigma_range").get<double>(), fit.sigma_range);
    EXPECT_DOUBLE_EQ(n.at("sigma_bearing").get<double>(), fit.sigma_bearing);
    EXPECT_EQ(n.at("windows"), fit.windows);
    EXPECT_EQ(j.at("mrclam_odometry_scale").at("v_scale"), 0.8);
    EXPECT_EQ(j.at("mrclam_odometry_scale").at("source"), "given");

    const auto f =
        testing::run(testing::appPath(app) + common + "fixed" + extra + " --json " + (out / "f"));
    ASSERT_EQ(f.status, 0) << f.output;
    const auto jf = nlohmann::json::parse(testing::readFile(out / "f"));
    const io::MrclamOptions defaults;
    EXPECT_EQ(jf.at("mrclam_noise").at("source"), "fixed");
    EXPECT_TRUE(jf.at("mrclam_noise").at("robots").empty());
    EXPECT_DOUBLE_EQ(jf.at("mrclam_noise").at("q_v").get<double>(),
                     defaults.velocity_noise_density);
    EXPECT_DOUBLE_EQ(jf.at("mrclam_noise").at("sigma_bearing").get<double>(),
                     defaults.sigma_bearing);
  }
  // Robot 2 alone has no other robot's Vicon once robot 1's is gone: auto keeps the defaults.
  std::filesystem::remove(dir / "Robot1_Groundtruth.dat");
  const auto r = testing::run(testing::appPath("ocslam-replay") + " -i " + dir.path() +
                              " --robot 2 --mrclam-noise auto -f std-ekf --json " + (out / "b"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("no other robot of this folder has Vicon"), std::string::npos)
      << r.output;
  EXPECT_EQ(nlohmann::json::parse(testing::readFile(out / "b")).at("mrclam_noise").at("source"),
            "fixed");
  // The option is MRCLAM's only, and takes auto or fixed.
  const auto bad = testing::run(testing::appPath("ocslam-replay") + " -i " + dir.path() +
                                " --mrclam-noise sometimes -f std-ekf");
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("--mrclam-noise: expected auto or fixed"), std::string::npos);
}
}  // namespace

}  // namespace ocslam
