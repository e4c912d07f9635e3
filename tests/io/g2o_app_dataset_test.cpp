// The g2o reader and writer (io/g2o.h) and ocslam-convert (docs/formats.md, "g2o"): a
// hand-written file whose recording was worked out by hand, the writer's edges for each model
// against hand-computed numbers, refusals, and the Victoria Park graph through g2o and back.
// This file holds the app and dataset-tier cases (tests/README.md); the topic's other tiers are in
// g2o_app_test.cpp, g2o_dataset_test.cpp, g2o_test.cpp.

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

/// The value after `label` on a line of ocslam-map's summary.
double summaryNumber(const std::string& out, const std::string& label) {
  const std::size_t at = out.find(label);
  if (at == std::string::npos) return NAN;
  return std::stod(out.substr(at + label.size()));
}

std::string summaryLine(const std::string& out, const std::string& label) {
  const std::size_t at = out.find(label);
  return at == std::string::npos ? "" : out.substr(at, out.find('\n', at) - at);
}

TEST(ConvertAppDataset, VictoriaParkThroughG2oReachesTheSameOptimum) {
  if (!std::filesystem::exists(victoriaPath())) GTEST_SKIP() << victoriaPath() << " is absent";
  TempDir dir;
  const std::string map = testing::appPath("ocslam-map") + " -q --input ";
  const auto direct = testing::run(map + q(victoriaPath()) + " --out " + q(dir / "vp.ref"));
  ASSERT_EQ(direct.status, 0) << direct.output;
  const auto convert = testing::run(testing::appPath("ocslam-convert") + " -q --input " +
                                    q(victoriaPath()) + " --to g2o --out " + q(dir / "vp.g2o"));
  ASSERT_EQ(convert.status, 0) << convert.output;
  const auto via = testing::run(map + q(dir / "vp.g2o"));  // the format is detected
  ASSERT_EQ(via.status, 0) << via.output;
  EXPECT_NE(via.output.find("(g2o)"), std::string::npos) << via.output;

  const double cost = summaryNumber(direct.output, "final cost");
  const double cost_g2o = summaryNumber(via.output, "final cost");
  EXPECT_NEAR(cost, 3091.97, 0.01) << direct.output;
  EXPECT_NEAR(cost_g2o, cost, 1e-6 * cost) << via.output;
  for (const std::string label : {"poses, landmarks", "factors", "residuals, free"})
    EXPECT_EQ(summaryLine(via.output, label), summaryLine(direct.output, label)) << label;
  EXPECT_EQ(summaryLine(via.output, "poses, landmarks"), "poses, landmarks  6969, 151");
  EXPECT_EQ(summaryLine(via.output, "factors"),
            "factors           6968 odometry, 3640 measurement, 0 known-landmark priors");

  // The reference as g2o: vertices at its estimates, with the same edges.
  const auto ref_g2o =
      testing::run(testing::appPath("ocslam-convert") + " -q --input " + q(victoriaPath()) +
                   " --to g2o --out " + q(dir / "ref.g2o") + " --reference " + q(dir / "vp.ref"));
  ASSERT_EQ(ref_g2o.status, 0) << ref_g2o.output;
  const io::MapReference ref = io::loadMapReference(dir / "vp.ref");
  const std::string text = testing::readFile(dir / "ref.g2o");
  const std::vector<double> last = record(text, "VERTEX_SE2", "6968");
  ASSERT_EQ(last.size(), 3u);
  EXPECT_EQ(last[0], ref.poses.back().x(0));
  EXPECT_EQ(last[1], ref.poses.back().x(1));
  const core::Recording a = io::loadG2o(dir / "vp.g2o"), b = io::loadG2o(dir / "ref.g2o");
  EXPECT_EQ(a.measurementCount(), b.measurementCount());
  EXPECT_EQ(a.steps[100].control, b.steps[100].control);
}
}  // namespace

}  // namespace ocslam
