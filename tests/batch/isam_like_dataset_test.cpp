// The incremental smoother (isam-like): zero noise gives the truth, it is causal (the estimate
// at step k does not depend on later data), it re-solves every N steps and reports finite NEES
// from its newest-pose and landmark marginals. The invariant suite
// (estimator_invariants_test.cpp) also runs it (PSD covariance, bit-identical repeats).
// This file holds the dataset-tier cases (tests/README.md); the topic's other tiers are in
// isam_like_test.cpp.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "isam_like_fixtures.h"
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

TEST(IsamLikeVictoriaPark, AfterEachBatchStepTheEstimateIsTheMapOfThePrefix) {
  // The same on real data: the Victoria Park graph (full-rank odometry, loop closures), batch
  // steps every 600 steps; at each cut k the newest pose and every landmark must be ocslam-map's
  // batch MAP of the first k + 1 poses, to 1e-6.
  const std::string path = testing::datasetsDir() + "/victoria_park_isam/victoria_park.txt";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent";
  io::VictoriaGraphOptions vo;
  vo.max_poses = 1801;
  const core::Recording full = io::loadVictoriaParkGraph(path, vo);
  ASSERT_EQ(full.steps.size(), 1801u);
  for (int k : {600, 1200, 1800}) {
    core::Recording rec = full;
    rec.steps.resize(k + 1);
    rec.truth.resize(k + 1);
    rec.steps.back().observations.clear();  // the batch step runs before step k's observations
    batch::IsamLike est({}, everyStep(600));
    replay::replay(rec, est);
    ASSERT_EQ(est.isamCounters().batch_steps_at.back(), k);
    EXPECT_EQ(est.isamCounters().ceres_fallbacks, 0);
    batch::MapOptions mo;
    mo.function_tolerance = mo.gradient_tolerance = mo.parameter_tolerance = 1e-16;
    const batch::MapResult map = replay::solveMapFromGuesses(rec, mo);
    ASSERT_TRUE(map.summary.usable);
    const estimators::SlamState& s = est.state();
    EXPECT_LT((s.robot() - map.poses.back().x).norm(), 1e-6) << "k = " << k;
    ASSERT_EQ(s.landmarkCount(), static_cast<int>(map.landmarks.size()));
    for (int slot = 0; slot < s.landmarkCount(); ++slot)
      EXPECT_LT((s.landmark(slot) - map.landmarks.at(s.idAt(slot))).norm(), 1e-6) << "k = " << k;
  }
}
}  // namespace

}  // namespace ocslam
