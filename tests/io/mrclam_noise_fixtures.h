#pragma once
// The helpers shared by the tiers of mrclam_noise_*test.cpp (tests/README.md).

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

#define SKIP_WITHOUT(folder) \
  if (!datasetAvailable(folder)) GTEST_SKIP() << "dataset folder " << folder << " is absent"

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

inline std::string line(const char* fmt, double a, double b, double c, double d) {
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
inline Planted writeRobot(const std::string& dir, int r, unsigned seed, int windows = 200) {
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

inline void writeCommon(const std::string& dir) {
  writeFile(dir + "/Barcodes.dat", kHeader + "1 5\n2 14\n3 41\n4 32\n5 23\n6 63\n7 81\n");
  writeFile(dir + "/Landmark_Groundtruth.dat", kHeader + "6 0.0 5.0 0.001 0.0\n7 3.0 -4.0 0 0\n");
}

inline io::OdometryScale scales(double v, double w) {
  io::OdometryScale s;
  s.v_scale = v;
  s.w_scale = w;
  return s;
}

inline void expectSameFit(const io::MrclamNoise& a, const io::MrclamNoise& b) {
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
}  // namespace

}  // namespace ocslam
