#pragma once
// The helpers shared by the tiers of outputs_*test.cpp (tests/README.md).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iterator>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "ocslam/app/plot.h"
#include "ocslam/core/angles.h"
#include "ocslam/core/input_error.h"
#include "ocslam/eval/exact_sum.h"
#include "ocslam/eval/truth_metrics.h"
#include "ocslam/io/corner_log.h"
#include "ocslam/output/accumulator_json.h"
#include "ocslam/output/monte_carlo_partial.h"
#include "ocslam/output/result_table.h"
#include "ocslam/output/trajectory_files.h"
#include "ocslam/replay/monte_carlo.h"
#include "ocslam/sim/simulator.h"
#include "test_support.h"
namespace ocslam {
namespace {

using testing::appPath;
using testing::run;
using testing::TempDir;

inline nlohmann::json replayResult(const std::string& input, double rmse_ekf, double rmse_ukf,
                                   bool ukf_scored = true) {
  nlohmann::json j = {{"input", input}, {"reference", "map"}, {"filters", nlohmann::json::array()}};
  j["filters"].push_back({{"name", "std-ekf"},
                          {"robot_position_rmse_m", rmse_ekf},
                          {"robot_pose_nees", 2 * rmse_ekf},
                          {"cpu_time_s", 1.0}});
  j["filters"].push_back(
      {{"name", "oc-ukf"},
       {"robot_position_rmse_m", ukf_scored ? nlohmann::json(rmse_ukf) : nlohmann::json()},
       {"cpu_time_s", 2.0}});
  return j;
}
}  // namespace

}  // namespace ocslam
