// The scenarios of ocslam-montecarlo --scenario (app::makeScenario; docs/simulation.md): what
// each variant changes in the simulated recordings.

#include <gtest/gtest.h>

#include <algorithm>

#include "ocslam/app/montecarlo_command.h"
#include "ocslam/core/recording.h"

namespace ocslam {
namespace {

TEST(Scenarios, Table1ClearKeepsEveryLandmarkAtLeast2Point5MetresFromThePath) {
  const app::Scenario clear = app::makeScenario("table1-clear", 1, 1);
  const core::Recording rec = clear.simulate(3);
  ASSERT_EQ(rec.truth_landmarks.size(), 20u);
  double nearest = 1e9;
  for (const auto& [id, p] : rec.truth_landmarks)
    for (const core::Pose2& x : rec.truth) nearest = std::min(nearest, (p - x.head<2>()).norm());
  EXPECT_GE(nearest, 2.5 - 0.01);  // the annuli are around the circle; the path is its polygon
  // The default map has landmarks far closer (0.67 m at map seed 1): the variant is a change.
  const core::Recording def = app::makeScenario("table1", 1, 1).simulate(3);
  double nearest_default = 1e9;
  for (const auto& [id, p] : def.truth_landmarks)
    for (const core::Pose2& x : def.truth)
      nearest_default = std::min(nearest_default, (p - x.head<2>()).norm());
  EXPECT_LT(nearest_default, 1.0);
}

}  // namespace
}  // namespace ocslam
