#pragma once
// The helpers shared by the tiers of map_*test.cpp (tests/README.md).

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "ocslam/batch/map_problem.h"
#include "ocslam/core/angles.h"
#include "ocslam/core/input_error.h"
#include "ocslam/io/corner_log.h"
#include "ocslam/io/map_reference.h"
#include "ocslam/io/victoria_park_isam.h"
#include "ocslam/models/ackermann_model.h"
#include "ocslam/models/range_bearing_model.h"
#include "ocslam/models/relative_pose_model.h"
#include "ocslam/models/unicycle_model.h"
#include "ocslam/output/map_reference_writer.h"
#include "ocslam/replay/map_initial_guess.h"
#include "ocslam/sim/simulator.h"
#include "test_support.h"
namespace ocslam {
namespace {

using testing::TempDir;

inline double positionRms(const std::vector<core::Pose2>& truth,
                          const std::vector<core::Pose2>& est) {
  double sum = 0.0;
  for (std::size_t k = 0; k < truth.size(); ++k)
    sum += (truth[k].head<2>() - est[k].head<2>()).squaredNorm();
  return std::sqrt(sum / truth.size());
}
}  // namespace

}  // namespace ocslam
