#pragma once
// The helpers shared by the tiers of isam_like_*test.cpp (tests/README.md).

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "ocslam/batch/isam_like.h"
#include "ocslam/batch/map_problem.h"
#include "ocslam/core/angles.h"
#include "ocslam/core/cpu_clock.h"
#include "ocslam/eval/truth_metrics.h"
#include "ocslam/io/victoria_park_isam.h"
#include "ocslam/models/relative_pose_model.h"
#include "ocslam/output/replay_files.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/replay/evaluation.h"
#include "ocslam/replay/map_initial_guess.h"
#include "ocslam/replay/replay_engine.h"
#include "ocslam/sim/simulator.h"
#include "test_support.h"
namespace ocslam {
namespace {

// Batch steps every N steps, odometry-only ones included (IsamLikeOptions::
// count_informative_steps off), so that a test knows where they fall.
inline batch::IsamLikeOptions everyStep(int n = 100) {
  batch::IsamLikeOptions io;
  io.batch_every = n;
  io.count_informative_steps = false;
  return io;
}
}  // namespace

}  // namespace ocslam
