// Data association (lib/ocslam/association): the provisional-landmark rule, gating and mutual
// exclusion, JCBB against nearest neighbour, and whole replays of recordings without ids (a
// simulated circle with injected clutter for every estimator, the raw Victoria Park log).
// This file holds the dataset-tier cases (tests/README.md); the topic's other tiers are in
// data_association_test.cpp.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "ocslam/association/data_associator.h"
#include "ocslam/estimators/frame_prediction.h"
#include "ocslam/estimators/slam_state.h"
#include "ocslam/io/victoria_park_raw.h"
#include "ocslam/models/range_bearing_model.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/replay/replay_engine.h"
#include "ocslam/sim/simulator.h"
#include "test_support.h"
namespace ocslam {
namespace {

using association::AssociationMethod;
using association::AssociatorOptions;
using association::DataAssociator;
using association::Decision;

TEST(DataAssociationReplay, VictoriaParkRawFirst300Frames) {
  if (!testing::datasetAvailable("victoria_park_raw/vp_laser_trees.txt"))
    GTEST_SKIP() << "victoria_park_raw is absent from " << testing::datasetsDir();
  io::VictoriaRawOptions vo;
  vo.max_scans = 300;
  const io::VictoriaRawData data =
      io::loadVictoriaParkRaw(testing::datasetsDir() + "/victoria_park_raw", vo);
  const core::Recording rec = io::toRecording(data, vo);
  ASSERT_EQ(rec.steps.size(), 300u);

  for (const std::string name : {"oc-ekf", "oc-ukf"}) {
    SCOPED_TRACE(name);
    auto est = registry::makeEstimator(name, {});
    DataAssociator assoc;
    replay::ReplayOptions options;
    options.associator = &assoc;
    const replay::ReplayResult res = replay::replay(rec, *est, options);
    const association::AssociatorCounters& a = res.association;
    // 49 trees in the first minute (every detection a new tree would give about 2000). The
    // replay is deterministic (fixed data, single thread, no random draws), so the count is
    // exact; on another compiler a different rounding could flip one gate decision, and then
    // this number is to be re-measured, not widened.
    EXPECT_EQ(res.final_map.size(), 49u);
    EXPECT_EQ(a.new_landmarks, static_cast<std::int64_t>(res.final_map.size()));
    EXPECT_GT(a.matched, 0.7 * static_cast<double>(a.observations));
    EXPECT_GT(a.clutter_dropped, 0);
    for (const replay::StepEstimate& s : res.trajectory) {
      ASSERT_TRUE(s.x.allFinite()) << "t = " << s.t;
      ASSERT_TRUE(s.P.allFinite()) << "t = " << s.t;
    }
    for (const auto& [id, m] : res.final_map) ASSERT_TRUE(m.p.allFinite()) << "landmark " << id;
    // The car drove about 90 m in the first minute; the estimate stays near the GPS track.
    const double t_end = res.trajectory.back().t;
    const io::VictoriaGpsFix* last_fix = nullptr;
    for (const io::VictoriaGpsFix& g : data.gps)
      if (g.t <= t_end) last_fix = &g;
    ASSERT_NE(last_fix, nullptr);
    std::size_t k = 0;
    while (k + 1 < res.trajectory.size() && res.trajectory[k + 1].t <= last_fix->t) ++k;
    const Eigen::Vector2d gps(last_fix->x, last_fix->y);
    EXPECT_LT((res.trajectory[k].x.head<2>() - gps).norm(), 10.0);
  }
}
}  // namespace

}  // namespace ocslam
