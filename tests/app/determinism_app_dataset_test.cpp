// Determinism (docs/reliability.md): the same inputs and seed give byte-identical outputs, for
// ocslam-replay on a simulated circle and on an excerpt of a real dataset, and for
// ocslam-montecarlo with any thread count.
// This file holds the app and dataset-tier cases (tests/README.md); the topic's other tiers are in
// determinism_app_test.cpp.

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

TEST(Determinism, ReplayOfARealDatasetExcerptIsRepeatable) {
  const std::string graph = testing::datasetsDir() + "/victoria_park_isam/victoria_park.txt";
  if (!fs::exists(graph)) GTEST_SKIP() << graph << " is absent";
  TempDir dir;
  for (const char* name : {"a", "b"}) {
    const auto r = run(appPath("ocslam-replay") + " -q --input " + graph +
                       " --max-poses 400 --filters std-ekf,oc-ukf --json " +
                       (dir / (std::string(name) + ".json")) + " --out-dir " +
                       (dir / (std::string(name) + "-csv")));
    ASSERT_EQ(r.status, 0) << r.output;
  }
  EXPECT_EQ(withoutCpuTimeLines(readFile(dir / "a.json")),
            withoutCpuTimeLines(readFile(dir / "b.json")));
  EXPECT_TRUE(contents(dir / "a-csv") == contents(dir / "b-csv"));
}
}  // namespace

}  // namespace ocslam
