// The g2o reader and writer (io/g2o.h) and ocslam-convert (docs/formats.md, "g2o"): a
// hand-written file whose recording was worked out by hand, the writer's edges for each model
// against hand-computed numbers, refusals, and the Victoria Park graph through g2o and back.
// This file holds the dataset-tier cases (tests/README.md); the topic's other tiers are in
// g2o_app_test.cpp, g2o_app_dataset_test.cpp, g2o_test.cpp.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "g2o_fixtures.h"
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

TEST(G2oRoundTrip, VictoriaParkGraphReloadsAsTheSameProblem) {
  if (!std::filesystem::exists(victoriaPath())) GTEST_SKIP() << victoriaPath() << " is absent";
  const core::Recording rec = io::loadVictoriaParkGraph(victoriaPath());
  TempDir dir;
  io::writeG2o(rec, dir / "vp.g2o");
  const core::Recording back = io::loadG2o(dir / "vp.g2o");
  ASSERT_EQ(back.steps.size(), 6969u);
  EXPECT_EQ(back.landmarkCount(), 151u);
  EXPECT_EQ(back.measurementCount(), 3640u);
  EXPECT_EQ(back.start, rec.start);
  double worst_q = 0.0, worst_r = 0.0;
  for (std::size_t k = 0; k < rec.steps.size(); ++k) {
    const core::Step &a = rec.steps[k], &b = back.steps[k];
    if (k + 1 < rec.steps.size()) {
      EXPECT_EQ(a.control, b.control) << k;
      worst_q = std::max(worst_q, (a.Q - b.Q).cwiseAbs().maxCoeff() / a.Q.cwiseAbs().maxCoeff());
    }
    ASSERT_EQ(a.observations.size(), b.observations.size()) << k;
    for (std::size_t i = 0; i < a.observations.size(); ++i) {
      EXPECT_EQ(a.observations[i].z, b.observations[i].z);
      worst_r =
          std::max(worst_r, (a.observations[i].R - b.observations[i].R).cwiseAbs().maxCoeff() /
                                a.observations[i].R.cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(worst_q, 1e-14);
  EXPECT_LT(worst_r, 1e-14);
}
}  // namespace

}  // namespace ocslam
