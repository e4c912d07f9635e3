// Determinism (docs/reliability.md): the same inputs and seed give byte-identical outputs, for
// ocslam-replay on a simulated circle and on an excerpt of a real dataset, and for
// ocslam-montecarlo with any thread count.
// This file holds the app-tier cases (tests/README.md); the topic's other tiers are in
// determinism_app_dataset_test.cpp.

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "determinism_fixtures.h"
#include "ocslam/io/corner_log.h"
#include "ocslam/sim/simulator.h"
#include "test_support.h"
namespace ocslam {
namespace {

/// Removes every "cpu_time_s" (and Monte-Carlo's timing and thread fields) recursively.
void eraseTimings(nlohmann::json& j) {
  if (j.is_object()) {
    for (const char* key : {"cpu_time_s", "cpu_time_per_run_s", "wall_time_s", "threads"})
      j.erase(key);
    for (auto& [key, value] : j.items()) eraseTimings(value);
  } else if (j.is_array()) {
    for (auto& value : j) eraseTimings(value);
  }
}

TEST(Determinism, ReplayGivesByteIdenticalJsonAndCsvAcrossRuns) {
  TempDir dir;
  sim::CircleScenario sc;
  sc.loops = 1;
  const std::string in = dir / "circle.clog";
  io::writeCornerLog(sim::simulate(sc, 11), in);
  for (const char* name : {"a", "b"}) {
    const auto r = run(appPath("ocslam-replay") + " -q --input " + in + " --filters all --json " +
                       (dir / (std::string(name) + ".json")) + " --out-dir " +
                       (dir / (std::string(name) + "-csv")));
    ASSERT_EQ(r.status, 0) << r.output;
  }
  const std::string a = readFile(dir / "a.json"), b = readFile(dir / "b.json");
  ASSERT_EQ(nlohmann::json::parse(a)["filters"].size(), 7u);
  // Byte for byte, except the lines with a CPU time.
  EXPECT_EQ(withoutCpuTimeLines(a), withoutCpuTimeLines(b));
  EXPECT_NE(withoutCpuTimeLines(a).find("robot_pose_nees"), std::string::npos);
  const auto ca = contents(dir / "a-csv"), cb = contents(dir / "b-csv");
  EXPECT_EQ(ca.size(), 15u);  // 7 trajectories, 7 final maps, the reference map
  EXPECT_TRUE(ca == cb) << "the per-step CSVs differ between two identical runs";
}

TEST(Determinism, MonteCarloCurvesAreByteIdenticalForAnySeedRepeatAndThreadCount) {
  TempDir dir;
  std::map<std::string, std::string> first;
  std::string first_json;
  int k = 0;
  for (const char* threads : {"1", "2", "8", "2"}) {
    SCOPED_TRACE(threads);
    const std::string tag = "run" + std::to_string(k++);
    const std::string csv = dir / (tag + "-csv"), json = dir / (tag + ".json");
    const auto r = run(appPath("ocslam-montecarlo") +
                       " -q --scenario table1 --loops 1 --runs 4 --seed 9 "
                       "--filters std-ekf,oc-ukf --threads " +
                       threads + " --json " + json + " --out-dir " + csv);
    ASSERT_EQ(r.status, 0) << r.output;
    auto j = nlohmann::json::parse(readFile(json));
    eraseTimings(j);
    const auto files = contents(csv);
    if (first.empty()) {
      first = files;
      first_json = j.dump();
      EXPECT_EQ(first.size(), 4u);  // curves and per-run records of each estimator
    } else {
      EXPECT_TRUE(files == first) << "curves differ";
      EXPECT_EQ(j.dump(), first_json);
    }
  }
}
}  // namespace

}  // namespace ocslam
