// The MRCLAM noise fit (io::fitMrclamNoise, docs/datasets.md "MRCLAM noise calibration"): on a
// small folder written here with known noise it recovers the noise exactly, rejecting the
// planted outliers and the windows with Vicon gaps; it never reads the excluded robot's truth;
// on mrclam7 it gives plausible values that differ per excluded robot; and the apps record the
// values they used in their JSON (--mrclam-noise).
// This file holds the dataset-tier cases (tests/README.md); the topic's other tiers are in
// mrclam_noise_app_test.cpp, mrclam_noise_app_dataset_test.cpp, mrclam_noise_test.cpp.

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

// Leave-one-out on mrclam7: each robot's noise comes from the other four, never from its own
// Vicon (a folder of links to mrclam7's files with the robot's truth replaced by a malformed
// file gives the same fit), in the range of SOURCE.md's figures (within a factor of 3), and
// different for every excluded robot.
TEST(MrclamNoiseFit, Mrclam7LeaveOneOut) {
  SKIP_WITHOUT("mrclam7");
  const std::string src = datasetsDir() + "/mrclam7";
  const io::MrclamOptions defaults;
  std::vector<io::MrclamNoise> fits;
  for (int k = 1; k <= 5; ++k) {
    SCOPED_TRACE("robot " + std::to_string(k));
    const io::OdometryScale scale = io::fitOdometryScale(src, k);
    const io::MrclamNoise fit = io::fitMrclamNoise(src, k, scale);
    std::vector<int> others;
    for (int r = 1; r <= 5; ++r)
      if (r != k) others.push_back(r);
    EXPECT_EQ(fit.robots, others);
    EXPECT_GT(fit.windows, 3000);
    EXPECT_GT(fit.measurements, 10000);
    EXPECT_LT(fit.velocity_windows_rejected, fit.windows / 10);
    EXPECT_LT(fit.turn_rate_windows_rejected, fit.windows / 10);
    EXPECT_LT(fit.range_rejected, fit.measurements / 10);
    EXPECT_LT(fit.bearing_rejected, fit.measurements / 10);
    auto within3 = [](double value, double reference) {
      return value > reference / 3 && value < reference * 3;
    };
    EXPECT_TRUE(within3(fit.velocity_noise_density, defaults.velocity_noise_density))
        << fit.velocity_noise_density;
    EXPECT_TRUE(within3(fit.turn_rate_noise_density, defaults.turn_rate_noise_density))
        << fit.turn_rate_noise_density;
    EXPECT_TRUE(within3(fit.sigma_range, defaults.sigma_range)) << fit.sigma_range;
    EXPECT_TRUE(within3(fit.sigma_bearing, defaults.sigma_bearing)) << fit.sigma_bearing;
    EXPECT_GT(fit.sigma_bearing_untrimmed, 2 * fit.sigma_bearing);  // the gross sightings

    TempDir copy;
    for (const auto& e : std::filesystem::directory_iterator(src))
      if (e.path().filename() != "Robot" + std::to_string(k) + "_Groundtruth.dat")
        std::filesystem::create_symlink(e.path(), copy / e.path().filename().string());
    writeFile(copy / ("Robot" + std::to_string(k) + "_Groundtruth.dat"), "garbage\n");
    expectSameFit(io::fitMrclamNoise(copy.path(), k, scale), fit);
    fits.push_back(fit);
  }
  for (std::size_t a = 0; a < fits.size(); ++a)
    for (std::size_t b = a + 1; b < fits.size(); ++b) {
      EXPECT_NE(fits[a].velocity_noise_density, fits[b].velocity_noise_density);
      EXPECT_NE(fits[a].sigma_range, fits[b].sigma_range);
      EXPECT_NE(fits[a].sigma_bearing, fits[b].sigma_bearing);
    }
}
}  // namespace

}  // namespace ocslam
