#pragma once
// The helpers shared by the tiers of g2o_*test.cpp (tests/README.md).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "ocslam/core/angles.h"
#include "ocslam/core/input_error.h"
#include "ocslam/io/corner_log.h"
#include "ocslam/io/g2o.h"
#include "ocslam/io/map_reference.h"
#include "ocslam/io/victoria_park_isam.h"
#include "ocslam/models/range_bearing_model.h"
#include "ocslam/models/relative_pose_model.h"
#include "ocslam/models/unicycle_model.h"
#include "ocslam/sim/simulator.h"
#include "test_support.h"
namespace ocslam {
namespace {

using testing::TempDir;
using testing::writeFile;

inline std::string q(const std::string& s) { return "'" + s + "'"; }

// Pose 10 at (1, 2, 0); pose 11 one metre ahead of it, turned by 90 degrees: (2, 2, pi/2).
// Landmark 20 is 3 m ahead of pose 11 and 4 m to its left: (2, 2) + C(pi/2) (3, 4) = (-2, 5).
// The EDGE_SE2 information diag(4, 1, 100) is the covariance diag(0.25, 1, 0.01) of g2o's
// error, which lives in the frame of the measured pose (turned by pi/2 from pose 10): in pose
// 10's frame the x and y variances swap, Q = diag(1, 0.25, 0.01). The EDGE_SE2_XY information
// [[2, 1], [1, 2]] has determinant 3 and inverse [[2, -1], [-1, 2]] / 3.
constexpr const char* kHandWritten =
    "# two poses and a landmark\n"
    "VERTEX_SE2 10 1 2 0\n"
    "VERTEX_SE2 11 2 2 1.5707963267948966\n"
    "VERTEX_XY 20 -2 5\n"
    "FIX 10\n"
    "EDGE_SE2 10 11 1 0 1.5707963267948966 4 0 0 1 0 100\n"
    "EDGE_SE2_XY 11 20 3 4 2 1 2\n";

/// The numbers after the first `tag ...` line of `text` whose first id is `id`.
inline std::vector<double> record(const std::string& text, const std::string& tag,
                                  const std::string& id) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::istringstream fields(line);
    std::string t, i;
    fields >> t >> i;
    if (t != tag || i != id) continue;
    std::vector<double> v;
    for (double x; fields >> x;) v.push_back(x);
    return v;
  }
  return {};
}

// ---- the Victoria Park graph through g2o -------------------------------------------------

inline std::string victoriaPath() {
  return testing::datasetsDir() + "/victoria_park_isam/victoria_park.txt";
}

// ---- ocslam-convert -----------------------------------------------------------------------

inline std::string convert() { return testing::appPath("ocslam-convert") + " -q"; }
}  // namespace

}  // namespace ocslam
