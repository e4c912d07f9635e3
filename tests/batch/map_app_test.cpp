// Batch MAP (lib/ocslam/batch): exact recovery on noise-free recordings for every motion model,
// marginal covariances against linear propagation, the simulated indoor square against truth
// and the OC-EKF, the real Victoria Park graph (both linear solvers), the reference file
// (round trip, malformed files) and the ocslam-map app.
// This file holds the app-tier cases (tests/README.md); the topic's other tiers are in
// map_dataset_test.cpp, map_test.cpp.

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "map_fixtures.h"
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

// ---------------------------------------------------------------------------------------------
// The app.

bool appBuilt() { return std::filesystem::exists(testing::appPath("ocslam-map")); }

TEST(OcslamMapApp, WritesALoadableReference) {
  if (!appBuilt()) GTEST_SKIP() << "ocslam-map is not built";
  TempDir dir;
  sim::IndoorScenario sc;
  sc.loops = 1;
  const core::Recording rec = sim::simulate(sc, 2);
  io::writeCornerLog(rec, dir / "in.clog");
  const auto r = testing::run(testing::appPath("ocslam-map") + " -q --input " + (dir / "in.clog") +
                              " --covariance --out " + (dir / "out.ref"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("Ceres Solver Report"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("normalised chi2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("corner-log"), std::string::npos) << r.output;  // detected
  const io::MapReference ref = io::loadMapReference(dir / "out.ref");
  ASSERT_EQ(ref.poses.size(), rec.steps.size());
  EXPECT_EQ(ref.landmarks.size(), rec.landmarkCount());
  EXPECT_TRUE(ref.poses.back().cov.has_value());
  EXPECT_LT(positionRms(rec.truth,
                        [&] {
                          std::vector<core::Pose2> p;
                          for (const auto& q : ref.poses) p.push_back(q.x);
                          return p;
                        }()),
            0.05);
}

TEST(OcslamMapApp, BadInputExitsTwoAndWritesNothing) {
  if (!appBuilt()) GTEST_SKIP() << "ocslam-map is not built";
  TempDir dir;
  sim::IndoorScenario sc;
  sc.loops = 1;
  std::string text = io::cornerLogText(sim::simulate(sc, 2));
  // Break the 5th line.
  std::size_t pos = 0;
  for (int i = 0; i < 4; ++i) pos = text.find('\n', pos) + 1;
  text.insert(pos, "ODOM not-a-number\n");
  testing::writeFile(dir / "bad.clog", text);
  auto r = testing::run(testing::appPath("ocslam-map") + " -q --input " + (dir / "bad.clog") +
                        " --out " + (dir / "out.ref"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(dir / "bad.clog:5:"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out.ref"));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()),
                          std::filesystem::directory_iterator()),
            1);  // only the input: no temporary left behind

  // A file of no known format, and bad usage.
  testing::writeFile(dir / "what.txt", "HELLO 1 2 3\n");
  r = testing::run(testing::appPath("ocslam-map") + " --input " + (dir / "what.txt") + " --out " +
                   (dir / "out.ref"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(dir / "what.txt:1:"), std::string::npos) << r.output;
  r = testing::run(testing::appPath("ocslam-map") + " --input " + (dir / "bad.clog") +
                   " --solver dense");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out.ref"));
}
}  // namespace

}  // namespace ocslam
