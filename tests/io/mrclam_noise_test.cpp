// The MRCLAM noise fit (io::fitMrclamNoise, docs/datasets.md "MRCLAM noise calibration"): on a
// small folder written here with known noise it recovers the noise exactly, rejecting the
// planted outliers and the windows with Vicon gaps; it never reads the excluded robot's truth;
// on mrclam7 it gives plausible values that differ per excluded robot; and the apps record the
// values they used in their JSON (--mrclam-noise).
// This file holds the unit-tier cases (tests/README.md); the topic's other tiers are in
// mrclam_noise_app_test.cpp, mrclam_noise_app_dataset_test.cpp, mrclam_noise_dataset_test.cpp.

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

TEST(MrclamNoiseFit, RecoversThePlantedNoiseOfASyntheticFolder) {
  TempDir dir;
  writeCommon(dir.path());
  writeRobot(dir.path(), 1, 11);
  const Planted p = writeRobot(dir.path(), 2, 22);
  const io::MrclamNoise fit = io::fitMrclamNoise(dir.path(), 1, scales(0.8, 0.6));
  EXPECT_EQ(fit.robots, std::vector<int>{2});
  EXPECT_EQ(fit.window_s, 1.0);
  EXPECT_EQ(fit.windows_vicon_gap, p.gap_windows);
  EXPECT_EQ(fit.windows, 199);  // 200 windows, one with a Vicon gap
  EXPECT_EQ(fit.velocity_windows_rejected, p.v_outliers);
  EXPECT_EQ(fit.turn_rate_windows_rejected, p.w_outliers);
  EXPECT_EQ(fit.measurements_vicon_gap, p.gap_sightings);
  EXPECT_EQ(fit.measurements, 199);
  EXPECT_EQ(fit.range_rejected, p.range_outliers);
  EXPECT_EQ(fit.bearing_rejected, p.bearing_outliers);
  // The kept residuals are the planted ones (to the text's rounding).
  const double qv = p.rms(p.v) * p.rms(p.v), qw = p.rms(p.w) * p.rms(p.w);
  EXPECT_NEAR(fit.velocity_noise_density, qv, 1e-6 * qv);
  EXPECT_NEAR(fit.turn_rate_noise_density, qw, 1e-6 * qw);
  EXPECT_NEAR(fit.sigma_range, p.rms(p.range), 1e-6);
  EXPECT_NEAR(fit.sigma_bearing, p.rms(p.bearing), 1e-6);
  // And near the distributions' sigmas: 0.02^2, 0.01^2 per 1 s window, 0.1 m, 0.02 rad.
  EXPECT_NEAR(fit.velocity_noise_density, 4e-4, 1.2e-4);
  EXPECT_NEAR(fit.turn_rate_noise_density, 1e-4, 3e-5);
  EXPECT_NEAR(fit.sigma_range, 0.1, 0.015);
  EXPECT_NEAR(fit.sigma_bearing, 0.02, 0.003);
  // The untrimmed figures keep the outliers.
  EXPECT_GT(fit.velocity_noise_density_untrimmed, 2 * fit.velocity_noise_density);
  EXPECT_GT(fit.sigma_range_untrimmed, 2 * fit.sigma_range);

  // A wrong odometry scale shows up as noise: the scale passed in is applied.
  const io::MrclamNoise unscaled = io::fitMrclamNoise(dir.path(), 1, scales(1.0, 1.0));
  EXPECT_GT(unscaled.velocity_noise_density, 10 * fit.velocity_noise_density);
  EXPECT_EQ(unscaled.sigma_range, fit.sigma_range);
}

TEST(MrclamNoiseFit, NeverReadsTheExcludedRobotsTruth) {
  TempDir dir;
  writeCommon(dir.path());
  writeRobot(dir.path(), 1, 11);
  writeRobot(dir.path(), 2, 22);
  const io::MrclamNoise both = io::fitMrclamNoise(dir.path(), 3, scales(0.8, 0.6));
  EXPECT_EQ(both.robots, (std::vector<int>{1, 2}));
  const io::MrclamNoise fit = io::fitMrclamNoise(dir.path(), 1, scales(0.8, 0.6));
  EXPECT_NE(fit.sigma_range, both.sigma_range);  // robot 1's data would change the fit
  // Robot 1's truth made malformed: reading it would throw, so the fit must not read it.
  writeFile(dir / "Robot1_Groundtruth.dat", kHeader + "not a row\n");
  expectSameFit(io::fitMrclamNoise(dir.path(), 1, scales(0.8, 0.6)), fit);
  std::filesystem::remove(dir / "Robot1_Groundtruth.dat");
  expectSameFit(io::fitMrclamNoise(dir.path(), 1, scales(0.8, 0.6)), fit);
  // Without another robot's Vicon there is nothing to fit on.
  EXPECT_THROW(io::fitMrclamNoise(dir.path(), 2, scales(0.8, 0.6)), core::InputError);
}
}  // namespace

}  // namespace ocslam
