// Scoring paths of the replay, at library level with hand-computed expectations: a GPS file
// as the reference (io::loadPositionFixes, eval::gpsReference), the choice of scored landmarks
// of a MAP reference (eval::trajectoryReference), and runs that fail the state health checks
// (counted in failed_runs, left out of the Monte-Carlo averages and of the partial results).
// This file holds the app-tier cases (tests/README.md); the topic's other tiers are in
// replay_scoring_dataset_test.cpp, replay_scoring_test.cpp.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <tuple>

#include "ocslam/core/angles.h"
#include "ocslam/core/input_error.h"
#include "ocslam/core/se2.h"
#include "ocslam/eval/alignment.h"
#include "ocslam/eval/reference.h"
#include "ocslam/io/mrclam.h"
#include "ocslam/io/position_fixes.h"
#include "ocslam/models/range_bearing_model.h"
#include "ocslam/models/unicycle_model.h"
#include "ocslam/output/monte_carlo_partial.h"
#include "ocslam/output/replay_files.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/replay/evaluation.h"
#include "ocslam/replay/monte_carlo.h"
#include "ocslam/sim/simulator.h"
#include "test_recordings.h"
#include "test_support.h"
namespace ocslam {
namespace {

/// The first `lines` lines of the bundled indoor recording, where the first record after line
/// 400 that starts with `prefix` keeps its first `keep` fields (tag, time, id) and gets `fields`
/// for the rest.
std::string indoorExcerpt(int lines, const std::string& prefix, int keep,
                          const std::string& fields) {
  std::ifstream in(testing::sourceDir() + "/data/indoor.clog");
  std::string out, line;
  bool replaced = false;
  bool cut = false;
  for (int n = 0; std::getline(in, line); ++n) {
    cut = cut || (n >= lines && line.rfind("ODOM ", 0) == 0);  // end after a whole step
    if (cut && line.rfind("KNOWN ", 0) != 0 && line.rfind("TRUTH_CORNER ", 0) != 0) continue;
    if (!replaced && n > 400 && line.rfind(prefix + " ", 0) == 0) {
      std::stringstream ss(line);
      std::string kept, token;
      for (int k = 0; k < keep && ss >> token; ++k) kept += token + " ";
      line = kept + fields;
      replaced = true;
    }
    out += line + "\n";
  }
  EXPECT_TRUE(replaced) << prefix;
  return out;
}

/// True when every estimator of a replay JSON has finite metrics or is flagged as failed.
void expectFiniteOrFlagged(const std::string& json_path, const std::string& what) {
  const nlohmann::json j = nlohmann::json::parse(testing::readFile(json_path));
  for (const auto& f : j.at("filters")) {
    if (!f.at("failure").is_null()) continue;
    for (const char* key : {"robot_position_rmse_m", "robot_pose_nees", "robot_heading_rmse_rad"})
      EXPECT_TRUE(f.at(key).is_number() && std::isfinite(f.at(key).get<double>()))
          << what << ": " << f.at("name") << " " << key << " = " << f.at(key);
  }
}

TEST(ValueRangeEdges, NoAppAbortsAndEveryPrintedNumberIsFiniteOrFlagged) {
  struct Edge {
    const char* name;
    const char* prefix;
    int keep;
    std::string fields;
  };
  const std::vector<Edge> edges = {
      {"smallest range", "CORNER", 3, "0.000001 0.779255 0.051213 0.0175"},
      {"largest range", "CORNER", 3, "1000000 0.779255 0.051213 0.0175"},
      {"fastest speed", "ODOM", 2, "10000 0.000767 0.00282842712474619 0.0141421356"},
      {"fastest turn", "ODOM", 2, "0.4 -10000 0.00282842712474619 0.0141421356"},
      {"truth at the edge", "TRUTH", 2, "1000000 -1000000 3"},
  };
  for (const Edge& e : edges) {
    testing::TempDir dir;
    const std::string input = dir / "edge.clog";
    std::ofstream(input) << indoorExcerpt(2600, e.prefix, e.keep, e.fields);
    const auto replay = testing::run(testing::appPath("ocslam-replay") + " -q -i " + input +
                                     " -f all,isam-like --json " + (dir / "r.json"));
    ASSERT_EQ(replay.status, 0) << e.name << "\n" << replay.output;  // the input is valid
    expectFiniteOrFlagged(dir / "r.json", e.name);
    const auto map = testing::run(testing::appPath("ocslam-map") + " -q -i " + input + " --out " +
                                  (dir / "map.ref"));
    // 0, or 1 when no initial guess is usable: never a signal (status -1 here).
    EXPECT_TRUE(map.status == 0 || map.status == 1) << e.name << "\n" << map.output;
    const auto obs = testing::run(testing::appPath("ocslam-observability") + " -q -i " + input +
                                  " --every 50 --json " + (dir / "o.json"));
    EXPECT_EQ(obs.status, 0) << e.name << "\n" << obs.output;
    EXPECT_EQ(obs.output.find("nan"), std::string::npos) << e.name << "\n" << obs.output;
  }
}
}  // namespace

}  // namespace ocslam
