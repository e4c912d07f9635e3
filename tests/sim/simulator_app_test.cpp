// The simulator (docs/simulation.md) and the ocslam-simulate app.
// This file holds the app-tier cases (tests/README.md); the topic's other tiers are in
// simulator_test.cpp.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "ocslam/core/angles.h"
#include "ocslam/io/corner_log.h"
#include "ocslam/sim/simulator.h"
#include "simulator_fixtures.h"
#include "test_support.h"
namespace ocslam {
namespace {

// ---- the app -----------------------------------------------------------------------------------

TEST(SimulatorApp, WritesALoadableRecording) {
  testing::TempDir dir;
  const std::string out = dir / "t1.clog";
  const testing::RunResult r = testing::run(testing::appPath("ocslam-simulate") +
                                            " --scenario table1 --seed 3 --loops 1 --out " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  const core::Recording rec = io::loadCornerLog(out);
  EXPECT_EQ(rec.steps.size(), 252u);  // round(2 pi / 0.025) + 1
  sim::CircleScenario s = shortCircle(1);
  EXPECT_EQ(testing::readFile(out), io::cornerLogText(sim::simulate(s, 3)));

  const std::string indoor = dir / "indoor.clog";
  const testing::RunResult ri =
      testing::run(testing::appPath("ocslam-simulate") +
                   " --scenario indoor --seed 2 --loops 1 --landmarks 30 --known 10 --no-noise"
                   " --out " +
                   indoor);
  ASSERT_EQ(ri.status, 0) << ri.output;
  const core::Recording rec_indoor = io::loadCornerLog(indoor);
  EXPECT_EQ(rec_indoor.truth_landmarks.size(), 30u);
  EXPECT_EQ(rec_indoor.known.size(), 10u);
  EXPECT_EQ(rec_indoor.steps[0].control(0), 0.4);  // no noise
}

TEST(SimulatorApp, BadOptionsExitNonZeroAndWriteNothing) {
  testing::TempDir dir;
  const std::string app = testing::appPath("ocslam-simulate");
  const std::string out = dir / "x.clog";
  for (const std::string& args :
       {std::string("--scenario nowhere --out ") + out, "--scenario table1 --bogus --out " + out,
        std::string("--scenario table1"), "--scenario table1 --loops zero --out " + out,
        "--scenario table1 --loops 0 --out " + out, "--scenario table1 --known 3 --out " + out,
        "--scenario indoor --known 99 --out " + out}) {
    const testing::RunResult r = testing::run(app + " " + args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find("ocslam-simulate"), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(out)) << args;
  }
  const testing::RunResult help = testing::run(app + " --help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.output.find("--scenario"), std::string::npos);
}
}  // namespace

}  // namespace ocslam
