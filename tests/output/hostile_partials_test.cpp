// Partial results are inputs too (docs/reliability.md): every field is checked strictly, and a
// name that could not be an estimator's never reaches a file name or a table.

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "ocslam/core/input_error.h"
#include "ocslam/output/monte_carlo_partial.h"
#include "ocslam/output/result_table.h"
#include "ocslam/replay/monte_carlo.h"
#include "ocslam/sim/simulator.h"
#include "test_support.h"

namespace ocslam {
namespace {

nlohmann::json validPartial() {
  sim::CircleScenario sc;
  sc.loops = 1;
  sc.landmarks = 6;
  replay::MonteCarloOptions o;
  o.runs = 2;
  o.seed = 4;
  const replay::MonteCarloResult mc = replay::runMonteCarlo(
      [&](std::uint64_t s) { return sim::simulate(sc, s); }, {"std-ekf", "oc-ukf"}, o);
  const nlohmann::json study = {{"scenario", "short"}, {"runs", 2}, {"health_interval", 100}};
  return output::partialJson(study, "t", {1, 1}, mc, 1);
}

/// The message of merging `j` written to a file, or "" when it merges.
std::string mergeError(const nlohmann::json& j, const std::string& path) {
  std::ofstream(path) << j.dump();
  try {
    output::mergePartials({path});
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(HostilePartials, EveryFieldIsCheckedStrictlyAndNamed) {
  const nlohmann::json base = validPartial();
  testing::TempDir dir;
  const std::string path = dir / "p.json";
  ASSERT_EQ(mergeError(base, path), "");
  const std::vector<std::pair<std::string, std::function<void(nlohmann::json&)>>> cases = {
      {"version 1.9", [](nlohmann::json& j) { j["version"] = 1.9; }},
      {"version 1", [](nlohmann::json& j) { j["version"] = 1; }},
      {"version as text", [](nlohmann::json& j) { j["version"] = "2"; }},
      {"first_run 0.5", [](nlohmann::json& j) { j["shard"]["first_run"] = 0.5; }},
      {"runs 4294967300", [](nlohmann::json& j) { j["shard"]["runs"] = 4294967300LL; }},
      {"study runs 4294967300", [](nlohmann::json& j) { j["study"]["runs"] = 4294967300LL; }},
      {"study runs 0", [](nlohmann::json& j) { j["study"]["runs"] = 0; }},
      {"negative first_run", [](nlohmann::json& j) { j["shard"]["first_run"] = -1; }},
      {"failed_runs -1", [](nlohmann::json& j) { j["filters"][0]["failed_runs"] = -1; }},
      {"negative cpu time", [](nlohmann::json& j) { j["filters"][0]["cpu_time_s"] = -2.0; }},
      {"negative wall time", [](nlohmann::json& j) { j["wall_time_s"] = -1.0; }},
      {"threads 0", [](nlohmann::json& j) { j["threads"] = 0; }},
      {"threads 2.5", [](nlohmann::json& j) { j["threads"] = 2.5; }},
      {"path in a name", [](nlohmann::json& j) { j["filters"][0]["name"] = "../../escaped"; }},
      {"markdown in a name", [](nlohmann::json& j) { j["filters"][0]["name"] = "a|b\n|c"; }},
      {"empty name", [](nlohmann::json& j) { j["filters"][0]["name"] = ""; }},
      {"duplicate names", [](nlohmann::json& j) { j["filters"][1]["name"] = "std-ekf"; }},
      {"diverged flag as number",
       [](nlohmann::json& j) { j["filters"][0]["per_run"][0]["diverged"] = 1; }},
      {"per_run missing", [](nlohmann::json& j) { j["filters"][0].erase("per_run"); }},
      {"per_run short", [](nlohmann::json& j) { j["filters"][0]["per_run"].erase(1); }},
      {"per_run out of order", [](nlohmann::json& j) { j["filters"][0]["per_run"][0]["run"] = 1; }},
      {"failed flag disagrees",
       [](nlohmann::json& j) { j["filters"][0]["per_run"][0]["failed"] = true; }},
      {"seed negative", [](nlohmann::json& j) { j["filters"][0]["per_run"][0]["seed"] = -1; }},
      {"diverged_runs disagrees", [](nlohmann::json& j) { j["filters"][0]["diverged_runs"] = 1; }},
  };
  for (const auto& [what, mutate] : cases) {
    nlohmann::json j = base;
    mutate(j);
    const std::string e = mergeError(j, path);
    EXPECT_EQ(e.rfind(path + ": ", 0), 0u) << what << ": '" << e << "'";
  }
}

TEST(HostilePartials, PartialsWithDifferentHealthIntervalsDoNotMerge) {
  nlohmann::json a = validPartial(), b = a;
  a["shard"] = {{"index", 1}, {"count", 2}, {"first_run", 0}, {"runs", 2}};
  a["study"]["runs"] = 4;
  b["study"]["runs"] = 4;
  b["study"]["health_interval"] = 10;
  b["shard"] = {{"index", 2}, {"count", 2}, {"first_run", 2}, {"runs", 2}};
  for (auto& f : b["filters"])
    for (int i = 0; i < 2; ++i) f["per_run"][i]["run"] = 2 + i;
  testing::TempDir dir;
  std::ofstream(dir / "a.json") << a.dump();
  std::ofstream(dir / "b.json") << b.dump();
  try {
    output::mergePartials({dir / "a.json", dir / "b.json"});
    ADD_FAILURE() << "partials of different studies merged";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("same study"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ocslam

namespace ocslam {
namespace {

TEST(HostileTables, NamesFromResultFilesCannotForgeRowsOrBreakTheFormats) {
  // A replay result whose input name carries a Markdown row, a CR, quotes and LaTeX specials.
  const std::string evil = "a|b\n| forged | row |\r\"q\",x_y&z%\\~^";
  const nlohmann::json result = {{"input", evil},
                                 {"reference", "truth"},
                                 {"filters",
                                  {{{"name", "std-ekf"},
                                    {"robot_position_rmse_m", 1.0},
                                    {"robot_heading_rmse_rad", 0.1},
                                    {"robot_pose_nees", 3.0},
                                    {"landmark_position_rmse_m", nullptr},
                                    {"landmark_position_nees", nullptr},
                                    {"cpu_time_s", 0.5}}}}};
  const output::ResultTable t = output::aggregateResults({{"r.json", result}});
  const std::string md = output::formatMarkdown(t);
  int rows = 0;
  for (char c : md) rows += c == '\n';
  EXPECT_EQ(rows, 3) << md;  // header, rule, one row: no forged row
  EXPECT_EQ(md.find('\r'), std::string::npos);
  EXPECT_NE(md.find("a\\|b"), std::string::npos) << md;
  const std::string csv = output::formatCsv(t);
  rows = 0;
  for (char c : csv) rows += c == '\n';
  EXPECT_EQ(rows, 2) << csv;
  EXPECT_EQ(csv.find('\r'), std::string::npos);
  EXPECT_NE(csv.find("\"\"q\"\""), std::string::npos) << csv;  // quotes doubled inside quotes
  const std::string tex = output::formatLatex(t);
  EXPECT_NE(tex.find("x\\_y\\&z\\%\\textbackslash{}\\textasciitilde{}\\textasciicircum{}"),
            std::string::npos)
      << tex;
  EXPECT_EQ(tex.find('\r'), std::string::npos);
}

}  // namespace
}  // namespace ocslam
