// The g2o reader and writer (io/g2o.h) and ocslam-convert (docs/formats.md, "g2o"): a
// hand-written file whose recording was worked out by hand, the writer's edges for each model
// against hand-computed numbers, refusals, and the Victoria Park graph through g2o and back.
// This file holds the app-tier cases (tests/README.md); the topic's other tiers are in
// g2o_app_dataset_test.cpp, g2o_dataset_test.cpp, g2o_test.cpp.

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

TEST(ConvertApp, HelpAndVersion) {
  const auto help = testing::run(convert() + " --help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.output.find("--to"), std::string::npos) << help.output;
  EXPECT_NE(help.output.find("--reference"), std::string::npos);
  const auto version = testing::run(convert() + " --version");
  EXPECT_EQ(version.status, 0);
  EXPECT_NE(version.output.find("ocslam-convert"), std::string::npos) << version.output;
}

TEST(ConvertApp, CornerLogToG2oAndBackAndTheOtherAppsReadG2o) {
  TempDir dir;
  sim::IndoorScenario sc;
  sc.loops = 1;
  io::writeCornerLog(sim::simulate(sc, 5), dir / "in.clog");
  auto r = testing::run(convert() + " --input " + q(dir / "in.clog") + " --to g2o --out " +
                        q(dir / "out.g2o") + " --vertices truth");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("odometry edges"), std::string::npos) << r.output;
  r = testing::run(convert() + " --input " + q(dir / "in.clog") + " --to corner-log --out " +
                   q(dir / "copy.clog"));
  ASSERT_EQ(r.status, 0) << r.output;
  const core::Recording a = io::loadCornerLog(dir / "in.clog"),
                        b = io::loadCornerLog(dir / "copy.clog");
  ASSERT_EQ(a.steps.size(), b.steps.size());
  EXPECT_EQ(a.steps.back().control, b.steps.back().control);
  EXPECT_EQ(a.measurementCount(), b.measurementCount());
  // replay, map and observability read the g2o file, detected and with --format g2o.
  for (const std::string app :
       {"ocslam-replay -f std-ekf", "ocslam-map", "ocslam-observability -f std-ekf"}) {
    for (const std::string format : {"", " --format g2o"}) {
      r = testing::run(testing::appPath(app) + " -q --input " + q(dir / "out.g2o") + format);
      EXPECT_EQ(r.status, 0) << app << format << "\n" << r.output;
    }
  }
}

TEST(ConvertApp, RefusesWhatDoesNotFitAndNeverOverwritesTheInput) {
  TempDir dir;
  writeFile(dir / "hand.g2o", kHandWritten);
  // Bad options and input exit 2; the refusal to overwrite an input is an output error (1).
  const struct {
    std::string args, expect;
    int status;
  } cases[] = {
      {" --to corner-log --out " + q(dir / "x.clog"),
       "corner-log output needs unicycle odometry and range-bearing measurements", 2},
      {" --to g2o --out " + q(dir / "hand.g2o"), "refusing to overwrite an input file", 1},
      {" --to tum --out " + q(dir / "x"), "--to must be g2o or corner-log", 2},
      {" --out " + q(dir / "x"), "--to is required", 2},
      {" --to g2o", "--out is required", 2},
      {" --to g2o --out " + q(dir / "x") + " --vertices truth", "has no truth", 2},
      {" --to g2o --out " + q(dir / "x") + " --lateral-sigma 0", "lateral-sigma", 2},
      {" --to g2o --out " + q(dir / "x") + " --reference " + q(dir / "missing.ref"), "missing.ref",
       2},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    const auto r = testing::run(convert() + " --input " + q(dir / "hand.g2o") + c.args);
    EXPECT_EQ(r.status, c.status) << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << r.output;
  }
  EXPECT_EQ(testing::readFile(dir / "hand.g2o"), kHandWritten);
  const auto entries = std::filesystem::directory_iterator(dir.path());
  EXPECT_EQ(std::distance(begin(entries), end(entries)), 1);  // nothing written
}

TEST(ConvertApp, AReferenceOfAnotherRecordingIsRefused) {
  TempDir dir;
  writeFile(dir / "hand.g2o", kHandWritten);
  writeFile(dir / "other.ref",
            "FORMAT ocslam-reference 1\nPOSE 0 0 0 0\nPOSE 1 1 0 0\nPOSE 2 2 0 0\n");
  auto r = testing::run(convert() + " --input " + q(dir / "hand.g2o") + " --to g2o --out " +
                        q(dir / "x.g2o") + " --reference " + q(dir / "other.ref"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("expected 2 POSE records"), std::string::npos) << r.output;
  writeFile(dir / "nolm.ref", "FORMAT ocslam-reference 1\nPOSE 0 1 2 0\nPOSE 1 2 2 1.5\n");
  r = testing::run(convert() + " --input " + q(dir / "hand.g2o") + " --to g2o --out " +
                   q(dir / "x.g2o") + " --reference " + q(dir / "nolm.ref"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("expected a LANDMARK record for landmark 20"), std::string::npos)
      << r.output;
  writeFile(dir / "good.ref",
            "FORMAT ocslam-reference 1\nPOSE 0 1 2 0\nPOSE 1 2 2 1.5\nLANDMARK 20 -2 5.5\n");
  r = testing::run(convert() + " --input " + q(dir / "hand.g2o") + " --to g2o --out " +
                   q(dir / "x.g2o") + " --reference " + q(dir / "good.ref"));
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string text = testing::readFile(dir / "x.g2o");
  EXPECT_EQ(record(text, "VERTEX_XY", "2"), (std::vector<double>{-2, 5.5}));
  EXPECT_EQ(record(text, "VERTEX_SE2", "1"), (std::vector<double>{2, 2, 1.5}));
}
}  // namespace

}  // namespace ocslam
