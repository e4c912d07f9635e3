// Your own estimator in the pipeline without editing ocslam (docs/extending.md): the example
// under examples/custom_estimator builds against an installed ocslam (cmake --install into a
// temporary prefix, find_package(ocslam)), registers its estimator and replays a recording
// through it next to two built-in ones.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "test_support.h"

namespace ocslam {
namespace {

using testing::run;
using testing::TempDir;

TEST(CustomEstimator, TheExampleBuildsAgainstAnInstalledOcslamAndRuns) {
  TempDir dir;
  const std::string prefix = dir / "prefix", build = dir / "build";
  auto r = run("cmake --install " + std::string(OCSLAM_BUILD_DIR) + " --prefix " + prefix);
  ASSERT_EQ(r.status, 0) << r.output;
  // Only public headers are installed: none that calls itself internal.
  r = run("grep -rl '^// Internal:' " + prefix + "/include/ocslam || true");
  EXPECT_EQ(r.output, "") << "internal headers installed";
  EXPECT_TRUE(std::filesystem::exists(prefix + "/include/ocslam/registry/estimator_registry.h"));
  r = run("cmake -S " + testing::sourceDir() + "/examples/custom_estimator -B " + build +
          " -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=" + prefix);
  ASSERT_EQ(r.status, 0) << r.output;
  r = run("cmake --build " + build + " -j2");
  ASSERT_EQ(r.status, 0) << r.output;
  r = run(build + "/custom_estimator " + testing::sourceDir() + "/data/indoor.clog");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* name : {"std-ekf", "inflated-ekf", "oc-ukf", "Robot pose NEES"})
    EXPECT_NE(r.output.find(name), std::string::npos) << name << " missing:\n" << r.output;
  // Its estimator runs and is scored: no "-" in its position RMSE cell.
  const std::size_t row = r.output.find("Robot position RMSE (m)");
  ASSERT_NE(row, std::string::npos);
  const std::string line = r.output.substr(row, r.output.find('\n', row) - row);
  EXPECT_EQ(line.find(" - "), std::string::npos) << line;
  r = run(build + "/custom_estimator " + (dir / "missing.clog"));
  EXPECT_EQ(r.status, 2) << r.output;
}

}  // namespace
}  // namespace ocslam
