// The CLI layer (docs/cli.md): every app answers --version and --help, logs go to stderr and
// results to stdout, hidden aliases of the 0.1 spellings still work, the exit statuses, the
// readable defaults, and the reference precedence of ocslam-replay (replay/reference_selection).
// This file holds the unit-tier cases (tests/README.md); the topic's other tiers are in
// cli_app_test.cpp.

#include "ocslam/app/cli.h"

#include <gtest/gtest.h>

#include <boost/program_options/errors.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "ocslam/app/app_main.h"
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

// Reference precedence: --reference (MAP) > --gps > TRUTH > none.
io::Dataset datasetWithTruth() {
  sim::CircleScenario sc;
  sc.loops = 1;
  io::Dataset d;
  d.recording = sim::simulate(sc, 4);
  return d;
}

TEST(ReferenceSelection, TruthWhenNothingElseAndNoneWithoutTruth) {
  io::Dataset d = datasetWithTruth();
  auto ref = replay::selectReference(d, {});
  ASSERT_TRUE(ref);
  EXPECT_EQ(ref->kind, "truth");
  d.recording.truth.clear();
  EXPECT_FALSE(replay::selectReference(d, {}));
}

TEST(ReferenceSelection, GpsBeatsTruthAndIsTheDefaultOfVictoriaRawWithGps) {
  TempDir dir;
  io::Dataset d = datasetWithTruth();
  std::string fixes;
  for (std::size_t k = 0; k < d.recording.steps.size(); ++k)
    fixes += std::to_string(d.recording.steps[k].t) + " " +
             std::to_string(d.recording.truth[k](0)) + " " +
             std::to_string(d.recording.truth[k](1)) + "\n";
  testing::writeFile(dir / "gps.txt", fixes);
  replay::ReferenceRequest req;
  req.gps_path = dir / "gps.txt";
  auto ref = replay::selectReference(d, req);
  ASSERT_TRUE(ref);
  EXPECT_EQ(ref->kind, "gps");
  EXPECT_FALSE(ref->has_heading);
  req.gps_path = "dataset";  // this dataset carries no GPS
  EXPECT_THROW(replay::selectReference(d, req), std::invalid_argument);
  d.format = io::DatasetFormat::kVictoriaRaw;
  d.gps = {{0.0, 0.0, 0.0}, {1.0, 0.1, 0.0}};
  ref = replay::selectReference(d, {});
  ASSERT_TRUE(ref);
  EXPECT_EQ(ref->kind, "gps");
}

TEST(ReferenceSelection, MapReferenceBeatsGpsAndMustCoverEveryStep) {
  TempDir dir;
  io::Dataset d = datasetWithTruth();
  d.format = io::DatasetFormat::kVictoriaRaw;
  d.gps = {{0.0, 0.0, 0.0}, {1.0, 0.1, 0.0}};
  io::MapReference map;
  for (std::size_t k = 0; k < d.recording.steps.size(); ++k)
    map.poses.push_back({d.recording.steps[k].t, d.recording.truth[k], std::nullopt});
  for (const auto& [id, p] : d.recording.truth_landmarks) map.landmarks[id] = {p, std::nullopt};
  output::writeMapReference(map, dir / "ref.txt");
  replay::ReferenceRequest req;
  req.map_path = dir / "ref.txt";
  req.gps_path = "dataset";
  req.landmarks = "all";
  auto ref = replay::selectReference(d, req);
  ASSERT_TRUE(ref);
  EXPECT_EQ(ref->kind, "map");
  EXPECT_EQ(ref->landmarks.size(), d.recording.truth_landmarks.size());
  req.landmarks = "some";
  EXPECT_THROW(replay::selectReference(d, req), std::invalid_argument);
  map.poses.pop_back();
  output::writeMapReference(map, dir / "short.txt");
  req.map_path = dir / "short.txt";
  req.landmarks = "all";
  EXPECT_THROW(replay::selectReference(d, req), core::InputError);
}

TEST(ExitStatus, RunMainMapsEachKindOfErrorToItsStatus) {
  using app::runMain;
  EXPECT_EQ(runMain("t", [] { return 0; }), 0);
  EXPECT_EQ(runMain("t", []() -> int { throw core::InputError("f.clog", 3, "expected x"); }), 2);
  EXPECT_EQ(runMain("t", []() -> int { throw app::UsageError("bad option"); }), 2);
  EXPECT_EQ(runMain("t", []() -> int { throw std::invalid_argument("unknown estimator"); }), 2);
  EXPECT_EQ(runMain("t", []() -> int { throw boost::program_options::unknown_option("--x"); }), 2);
  EXPECT_EQ(runMain("t", []() -> int { throw std::runtime_error("out.json: write error"); }), 1);
  EXPECT_EQ(runMain("t", []() -> int { throw std::logic_error("broken invariant"); }), 3);
  EXPECT_EQ(runMain("t", []() -> int { throw std::out_of_range("vector::at"); }), 3);
}
}  // namespace

}  // namespace ocslam
