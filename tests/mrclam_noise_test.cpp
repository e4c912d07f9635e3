// The MRCLAM noise fit (io::fitMrclamNoise, docs/datasets.md "MRCLAM noise calibration"): on a
// small folder written here with known noise it recovers the noise exactly, rejecting the
// planted outliers and the windows with Vicon gaps; it never reads the excluded robot's truth;
// on mrclam7 it gives plausible values that differ per excluded robot; and the apps record the
// values they used in their JSON (--mrclam-noise).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "ocslam/core/angles.h"
#include "ocslam/core/input_error.h"
#include "ocslam/io/mrclam.h"
#include "test_support.h"

namespace ocslam {
namespace {

using ocslam::testing::datasetAvailable;
using ocslam::testing::datasetsDir;
using ocslam::testing::TempDir;
using ocslam::testing::writeFile;

const std::string kHeader = "# h\n# h\n# h\n# h\n";

/// The noise planted in one synthetic robot, as the fit should see it.
struct Planted {
  std::vector<double> v, w, range, bearing;  // residuals the fit must keep
  int v_outliers = 0, w_outliers = 0, range_outliers = 0, bearing_outliers = 0;
  int gap_windows = 0, gap_sightings = 0;
  double rms(const std::vector<double>& r) const {
    double s = 0;
    for (double x : r) s += x * x;
    return std::sqrt(s / static_cast<double>(r.size()));
  }
};

std::string line(const char* fmt, double a, double b, double c, double d) {
  char buf[160];
  std::snprintf(buf, sizeof buf, fmt, a, b, c, d);
  return buf;
}

/// Robot `r` of `dir`: `windows` windows of 1 s from t = 0. Commanded v 0.625 m/s and w 0.05
/// rad/s (odometry rows every 0.1 s); under odometry scales (0.8, 0.6) that is 0.5 m and 0.03
/// rad per window, and Vicon moves 0.5 + e_v along the mid-window heading and turns 0.03 + e_w,
/// linearly within the window, sampled every 10 ms. Window 10 has a 0.3 s Vicon gap; windows
/// 20, 40 and 60 have a gross v error, window 30 a gross w error. One sighting per window of
/// landmark 6 or 7 with range and bearing noise; four are gross.
Planted writeRobot(const std::string& dir, int r, unsigned seed, int windows = 200) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> ev(0.0, 0.02), ew(0.0, 0.01), er(0.0, 0.1), eb(0.0, 0.02);
  const Eigen::Vector2d l6(0.0, 5.0), l7(3.0, -4.0);
  Planted p;
  std::string odo = kHeader, vicon = kHeader, meas = kHeader;
  for (int i = 0; i <= windows * 10; ++i) {
    char row[64];
    std::snprintf(row, sizeof row, "%.3f 0.625 0.05\n", i * 0.1);
    odo += row;
  }
  double x = 0, y = 0, th = 0;
  for (int k = 0; k < windows; ++k) {
    double dv = ev(gen), dw = ew(gen);
    const bool gap = k == 10;
    if (k == 20 || k == 40 || k == 60) {
      dv = 0.5;
      ++p.v_outliers;
    }
    if (k == 30) {
      dw = 0.3;
      ++p.w_outliers;
    }
    if (gap) {
      ++p.gap_windows;
    } else {
      if (std::abs(dv) < 0.4) p.v.push_back(dv);
      if (std::abs(dw) < 0.2) p.w.push_back(dw);
    }
    const double mid = th + 0.5 * (0.03 + dw);
    const double dist = 0.5 + dv, turn = 0.03 + dw;
    auto at = [&](double s) {
      return Eigen::Vector3d(x + s * dist * std::cos(mid), y + s * dist * std::sin(mid),
                             th + s * turn);
    };
    for (int j = 0; j < 100; ++j) {
      if (gap && j >= 20 && j < 50) continue;  // 0.3 s without Vicon
      const Eigen::Vector3d q = at(j / 100.0);
      vicon += line("%.3f %.12f %.12f %.12f\n", k + j / 100.0, q(0), q(1), core::wrapAngle(q(2)));
    }
    // A sighting at k + 0.35 (between Vicon samples in window 10's gap).
    const Eigen::Vector3d q = at(0.35);
    const Eigen::Vector2d d = (k % 2 ? l7 : l6) - q.head<2>();
    double nr = er(gen), nb = eb(gen);
    if (k == 15 || k == 25) {
      nr = 3.0;
      ++p.range_outliers;
    }
    if (k == 35 || k == 45) {
      nb = 0.6;
      ++p.bearing_outliers;
    }
    const double range = d.norm() + nr;
    const double bearing = core::wrapAngle(std::atan2(d.y(), d.x()) - q(2) + nb);
    meas += line("%.3f %.0f %.9f %.9f\n", k + 0.35, k % 2 ? 81 : 63, range, bearing);
    if (gap) {
      ++p.gap_sightings;
    } else {  // a range outlier's bearing is ordinary noise, and the other way round
      if (k != 15 && k != 25) p.range.push_back(nr);
      if (k != 35 && k != 45) p.bearing.push_back(nb);
    }
    const Eigen::Vector3d e = at(1.0);
    x = e(0);
    y = e(1);
    th = e(2);
  }
  vicon += line("%.3f %.12f %.12f %.12f\n", windows, x, y, core::wrapAngle(th));
  const std::string robot = dir + "/Robot" + std::to_string(r);
  writeFile(robot + "_Odometry.dat", odo);
  writeFile(robot + "_Groundtruth.dat", vicon);
  writeFile(robot + "_Measurement.dat", meas);
  return p;
}

void writeCommon(const std::string& dir) {
  writeFile(dir + "/Barcodes.dat", kHeader + "1 5\n2 14\n3 41\n4 32\n5 23\n6 63\n7 81\n");
  writeFile(dir + "/Landmark_Groundtruth.dat", kHeader + "6 0.0 5.0 0.001 0.0\n7 3.0 -4.0 0 0\n");
}

io::OdometryScale scales(double v, double w) {
  io::OdometryScale s;
  s.v_scale = v;
  s.w_scale = w;
  return s;
}

void expectSameFit(const io::MrclamNoise& a, const io::MrclamNoise& b) {
  EXPECT_EQ(a.velocity_noise_density, b.velocity_noise_density);
  EXPECT_EQ(a.turn_rate_noise_density, b.turn_rate_noise_density);
  EXPECT_EQ(a.sigma_range, b.sigma_range);
  EXPECT_EQ(a.sigma_bearing, b.sigma_bearing);
  EXPECT_EQ(a.robots, b.robots);
  EXPECT_EQ(a.windows, b.windows);
  EXPECT_EQ(a.measurements, b.measurements);
  EXPECT_EQ(a.range_rejected, b.range_rejected);
  EXPECT_EQ(a.bearing_rejected, b.bearing_rejected);
}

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

#define SKIP_WITHOUT(folder) \
  if (!datasetAvailable(folder)) GTEST_SKIP() << "dataset folder " << folder << " is absent"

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
