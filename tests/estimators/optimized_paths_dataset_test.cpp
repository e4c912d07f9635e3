// The optimised paths (one-pass symmetric covariance downdate, in-place cross-covariance
// propagation and augmentation, hand-written 2 x 2 Kalman gain, fixed-size sigma-point
// transforms, GEMM moments of the full-state UKF) give the estimates of straightforward
// textbook implementations written here with dense matrices (full n x n Phi, full m x n H), to
// 1e-9 relative to the scale of the compared quantity, on fixed recordings.
// This file holds the dataset-tier cases (tests/README.md); the topic's other tiers are in
// optimized_paths_test.cpp.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <functional>
#include <map>
#include <optional>
#include <random>

#include "linearization_points.h"
#include "ocslam/estimators/constant_size_ukf.h"
#include "ocslam/estimators/full_state_ukf.h"
#include "ocslam/estimators/slam_state.h"
#include "ocslam/io/victoria_park_isam.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/sim/simulator.h"
#include "optimized_paths_fixtures.h"
#include "test_support.h"
namespace ocslam {
namespace {

INSTANTIATE_TEST_SUITE_P(OptimizedPaths, EveryConstantSizeEstimator,
                         ::testing::ValuesIn(constantSizeEstimators()), [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

TEST_P(EveryConstantSizeEstimator, EveryStepMatchesTheDenseTextbookStepOnVictoriaPark) {
  if (!testing::datasetAvailable("victoria_park_isam/victoria_park.txt"))
    GTEST_SKIP() << "no Victoria Park graph under " << testing::datasetsDir();
  if (registry::findEstimator(GetParam()).needs_truth) GTEST_SKIP() << "the graph has no truth";
  io::VictoriaGraphOptions vo;
  vo.max_poses = 700;  // Cartesian measurements, 3-D odometry, several observations a step
  const core::Recording rec = io::loadVictoriaParkGraph(
      testing::datasetsDir() + "/victoria_park_isam/victoria_park.txt", vo);
  estimators::EstimatorOptions opt;
  opt.log_jacobians = true;
  auto est = registry::makeEstimator(GetParam(), opt);
  Oracle(rec, *est).run();
}

TEST(OptimizedPaths, StdEkfMatchesADenseTextbookEkfOnVictoriaPark) {
  if (!testing::datasetAvailable("victoria_park_isam/victoria_park.txt"))
    GTEST_SKIP() << "no Victoria Park graph under " << testing::datasetsDir();
  io::VictoriaGraphOptions vo;
  vo.max_poses = 1500;
  compareWholeRun<TextbookEkf>(
      io::loadVictoriaParkGraph(testing::datasetsDir() + "/victoria_park_isam/victoria_park.txt",
                                vo),
      "std-ekf");
}
}  // namespace

}  // namespace ocslam
