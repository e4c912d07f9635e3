// The CLI layer (docs/cli.md): every app answers --version and --help, logs go to stderr and
// results to stdout, hidden aliases of the 0.1 spellings still work, the exit statuses, the
// readable defaults, and the reference precedence of ocslam-replay (replay/reference_selection).
// This file holds the app-tier cases (tests/README.md); the topic's other tiers are in
// cli_test.cpp.

#include <gtest/gtest.h>

#include <boost/program_options/errors.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "ocslam/app/app_main.h"
#include "ocslam/app/cli.h"
#include "ocslam/app/input.h"
#include "ocslam/core/input_error.h"
#include "ocslam/io/corner_log.h"
#include "ocslam/io/map_reference.h"
#include "ocslam/output/map_reference_writer.h"
#include "ocslam/output/version.h"
#include "ocslam/replay/reference_selection.h"
#include "ocslam/sim/simulator.h"
#include "test_recordings.h"
#include "test_support.h"
namespace ocslam {
namespace {

using testing::appPath;
using testing::run;
using testing::TempDir;

const char* const kApps[] = {"ocslam-replay",        "ocslam-montecarlo", "ocslam-map",
                             "ocslam-observability", "ocslam-simulate",   "ocslam-table"};

/// Runs `cmd` with stdout and stderr captured apart: {status, stdout, stderr}.
struct Split {
  int status;
  std::string out, err;
};
Split runSplit(const TempDir& dir, const std::string& cmd) {
  const std::string out = dir / "stdout.txt", err = dir / "stderr.txt";
  const auto r = run("{ " + cmd + " >" + out + " 2>" + err + "; }");
  return {r.status, testing::readFile(out), testing::readFile(err)};
}

TEST(Cli, EveryAppAnswersVersionAndHelp) {
  for (const char* app : kApps) {
    auto r = run(appPath(app) + " --version");
    EXPECT_EQ(r.status, 0) << app << r.output;
    EXPECT_EQ(r.output, std::string(app) + " " + output::version() + "\n");
    r = run(appPath(app) + " --help");
    EXPECT_EQ(r.status, 0) << app << r.output;
    EXPECT_NE(r.output.find("--version"), std::string::npos) << app;
    EXPECT_NE(r.output.find("--quiet"), std::string::npos) << app;
    // Hidden aliases are not shown; numbers print as written.
    for (const char* hidden : {"csv-dir", "-j [", "--csv ", "0000000"})
      EXPECT_EQ(r.output.find(hidden), std::string::npos) << app << ": " << hidden;
  }
  EXPECT_NE(run(appPath("ocslam-replay") + " --help").output.find("(=0.1)"), std::string::npos);
}

TEST(Cli, LogsGoToStderrAndStdoutHoldsOnlyTheTable) {
  TempDir dir;
  const std::string in = smallRecording(dir);
  auto r = runSplit(dir, appPath("ocslam-replay") + " -i " + in + " -f std-ekf,oc-ekf");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("Replay of ", 0), 0u) << r.out;  // the table's title first
  EXPECT_EQ(r.out.find("running"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("running std-ekf"), std::string::npos) << r.err;
  r = runSplit(dir, appPath("ocslam-montecarlo") + " --loops 1 --runs 2 -f std-ekf --threads 1");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.find("runs\n"), std::string::npos) << r.out;  // no "2/2 runs" progress
  EXPECT_NE(r.err.find("2/2 runs"), std::string::npos) << r.err;
  r = runSplit(
      dir, appPath("ocslam-simulate") + " --scenario table1 --loops 1 --out " + (dir / "sim.clog"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("wrote"), std::string::npos);
  // -q silences the logs.
  r = runSplit(dir, appPath("ocslam-replay") + " -q -i " + in + " -f std-ekf");
  ASSERT_EQ(r.status, 0);
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(Cli, HiddenAliasesOfTheOldSpellingsStillWork) {
  TempDir dir;
  const std::string in = smallRecording(dir);
  auto r = run(appPath("ocslam-montecarlo") + " -q --loops 1 --runs 2 -f std-ekf --threads 1 -j " +
               (dir / "mc.json") + " --csv-dir " + (dir / "curves"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "mc.json"));
  EXPECT_TRUE(std::filesystem::exists(dir / "curves/std-ekf_curves.csv"));
  r = run(appPath("ocslam-replay") + " -q -i " + in + " -f std-ekf -j" + (dir / "r.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(nlohmann::json::parse(testing::readFile(dir / "r.json"))["version"], output::version());
  r = run(appPath("ocslam-table") + " " + (dir / "r.json") + " --format=markdown");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("| small.clog | truth | std-ekf | 1 |"), std::string::npos);
  r = run(appPath("ocslam-observability") + " -q -i " + in + " -f std-ekf --csv " +
          (dir / "obs.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "obs.csv"));
  r = run(appPath("ocslam-map") + " -q -i " + in + " --max-poses 20 -o " + (dir / "ref.txt"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "ref.txt"));
}

TEST(Cli, ExitStatuses) {
  TempDir dir;
  const std::string in = smallRecording(dir);
  // 2: bad usage, bad input (the file named).
  for (const char* app : kApps) EXPECT_EQ(run(appPath(app) + " --no-such-option").status, 2) << app;
  EXPECT_EQ(run(appPath("ocslam-replay") + " -i " + in + " --max-poses 0").status, 2);
  EXPECT_EQ(run(appPath("ocslam-simulate") + " --scenario nope --out " + (dir / "x")).status, 2);
  EXPECT_EQ(run(appPath("ocslam-simulate") + " --out " + (dir / "x")).status, 2);
  const std::string missing = dir / "missing.clog";
  auto r = run(appPath("ocslam-replay") + " -i " + missing);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find(missing), std::string::npos) << r.output;
  // 1: the output cannot be written.
  r = run(appPath("ocslam-replay") + " -q -i " + in + " -f std-ekf --json " +
          (dir / "no/such/dir/r.json"));
  EXPECT_EQ(r.status, 1) << r.output;
  r = run(appPath("ocslam-simulate") + " --scenario table1 --loops 1 --out " +
          (dir / "no/such/dir/s.clog"));
  EXPECT_EQ(r.status, 1) << r.output;
}

TEST(Cli, DefaultTextIsTheShortestRoundTrip) {
  EXPECT_EQ(app::defaultText(0.1), "0.1");
  EXPECT_EQ(app::defaultText(0.997), "0.997");
  EXPECT_EQ(app::defaultText(1e-9), "1e-09");
  EXPECT_EQ(app::defaultText(1.0), "1");
  EXPECT_EQ(app::defaultText(0.1 + 0.2), "0.30000000000000004");
}

TEST(Cli, MaxPosesCutsEveryFormatOneWay) {
  TempDir dir;
  app::InputOptions input;
  input.path = smallRecording(dir);
  input.max_poses = 30;
  const io::Dataset d = app::loadInput(input, app::inputFormat(input));
  EXPECT_EQ(d.recording.steps.size(), 30u);
  EXPECT_EQ(d.recording.truth.size(), 30u);
}
}  // namespace

}  // namespace ocslam
