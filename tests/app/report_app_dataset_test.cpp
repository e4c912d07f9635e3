// tools/ocslam-report (docs/report.md): the quick report runs, has every section, a claim
// table with computed verdicts and its figures, and still matches the committed example in
// docs/report-quick/ to the digits shown (timings and provenance excepted).

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "test_support.h"

namespace fs = std::filesystem;
using namespace ocslam::testing;

namespace {

std::string reportTool() { return sourceDir() + "/tools/ocslam-report"; }
std::string buildDir() { return OCSLAM_BUILD_DIR; }

/// One quick report for the whole suite (it takes about a minute).
class Report : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    out_ = *dir_ / "report";
    const RunResult r = run("OCSLAM_DATASETS='" + datasetsDir() + "' " + reportTool() +
                            " --quick -q --out '" + out_ + "' --bin '" + buildDir() + "'");
    status_ = r.status;
    output_ = r.output;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string readme() { return readFile(out_ + "/README.md"); }

  static TempDir* dir_;
  static std::string out_, output_;
  static int status_;
};
TempDir* Report::dir_ = nullptr;
std::string Report::out_, Report::output_;
int Report::status_ = -1;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

/// The report with what depends on the machine masked: the provenance block, every time
/// (a number with a unit: s, µs, ×), every fitted exponent (n^x), and the verdict of a claim
/// whose evidence holds such a figure. Figure lines are left out (they need matplotlib).
std::string masked(const std::string& text) {
  static const std::regex timing(R"(-?[0-9][0-9.e+-]*\s?(s|µs|×)(?![A-Za-z])|n\^-?[0-9.]+)");
  static const std::regex verdict(
      R"(\*\*(holds|does not hold|undecided|not testable here|not measurable here)\*\*)");
  // A comparison row's side ("claimed", "other", "neither") is a verdict too.
  static const std::regex side(R"(\| (claimed|other|neither) \|$)");
  static const std::regex claim_count(R"(^[0-9]+ claims: [0-9]+ hold)");
  // Which state sizes the full-UKF reaches within its time budget depends on the machine's
  // speed: the list of sizes and the cost table's empty cells are masked too.
  static const std::regex sizes(R"(over n = [0-9, ]+)");
  static const std::regex empty_cell(R"(\| - (?=\|))");
  std::string out;
  bool in_provenance = false, in_cost = false;
  for (const std::string& l : lines(text)) {
    if (l.rfind("## ", 0) == 0) in_cost = l.rfind("## Cost", 0) == 0;
    if (l == "<!-- provenance -->") in_provenance = true;
    if (in_provenance) {
      if (l == "<!-- /provenance -->") in_provenance = false;
      continue;
    }
    if (l.rfind("![", 0) == 0) continue;  // figures: present only with matplotlib
    // The count of claims that hold includes the timing claims' verdicts (masked below on their
    // own lines); each claim's line still shows any other verdict that changed.
    if (std::regex_search(l, claim_count)) continue;
    std::string m = std::regex_replace(std::regex_replace(l, sizes, "over n = N"), timing, "T");
    if (in_cost) m = std::regex_replace(m, empty_cell, "| T ");
    if (m != l) m = std::regex_replace(std::regex_replace(m, verdict, "V"), side, "| V |");
    out += m + "\n";
  }
  return out;
}

TEST_F(Report, QuickReportHasEverySectionTheClaimsAndTheFigures) {
  ASSERT_EQ(status_, 0) << output_;
  const std::string md = readme();
  for (const char* section :
       {"## Provenance", "## The paper's claims",
        "## Table I:", "## Table II:", "## Table III:", "### Simulated indoor run",
        "### Real indoor data", "## Table IV:", "## Cost:", "## Observability:"})
    EXPECT_NE(md.find(std::string("\n") + section), std::string::npos) << section;
  // Provenance: commit, build, libraries, machine, seeds, per-study wall times, checksums.
  for (const char* item : {"| ocslam |", "commit", "| build |", "| libraries |", "| machine |",
                           "| seeds |", "| study | wall |", "| table1 |", "| observability |"})
    EXPECT_NE(md.find(item), std::string::npos) << item;

  // The claim table: at least ten rows, each with a section of the paper, a rule, evidence and
  // a computed verdict; the same verdicts as report.json.
  const nlohmann::json j = nlohmann::json::parse(readFile(out_ + "/report.json"));
  ASSERT_GE(j.at("claims").size(), 10u);
  const std::set<std::string> verdicts{"holds", "does not hold", "undecided", "not testable here",
                                       "not measurable here"};
  int holds = 0;
  for (const auto& c : j.at("claims")) {
    const std::string v = c.at("verdict");
    EXPECT_TRUE(verdicts.count(v)) << v;
    holds += v == "holds";
    EXPECT_FALSE(c.at("section").get<std::string>().empty());
    EXPECT_FALSE(c.at("rule").get<std::string>().empty());
    EXPECT_FALSE(c.at("evidence").get<std::string>().empty());
    // A decided statistical claim carries its comparisons in the form of ocslam-table
    // --compare --json (docs/outputs.md).
    for (const auto& comp : c.at("comparisons"))
      for (const char* key : {"a", "b", "n"}) EXPECT_TRUE(comp.contains(key)) << key;
    const std::string row = "| " + c.at("id").get<std::string>() + " | ";
    const auto at = md.find(row);
    ASSERT_NE(at, std::string::npos) << row;
    const std::string line = md.substr(at, md.find('\n', at) - at);
    EXPECT_NE(line.find("**" + v + "**"), std::string::npos) << line;
  }
  // The sections whose inputs are simulated are always measured: their claims have verdicts.
  for (const auto& c : j.at("claims")) {
    const std::string id = c.at("id");
    if (id == "C2" || id == "C6" || id == "C17" || id == "C18") {
      EXPECT_NE(c.at("verdict"), "not measurable here") << id << ": " << c.at("evidence");
    }
  }
  EXPECT_GT(holds, 0);

  // Every figure the report shows exists, with the PNG signature; and there are figures for
  // the Monte-Carlo tables, the indoor replay and the cost section when matplotlib is there.
  const std::regex image(R"(!\[[^\]]*\]\(([^)]+)\))");
  int shown = 0;
  for (std::sregex_iterator it(md.begin(), md.end(), image), end; it != end; ++it) {
    const std::string png = out_ + "/" + (*it)[1].str();
    ASSERT_TRUE(fs::exists(png)) << png;
    EXPECT_EQ(readFile(png).substr(1, 3), "PNG") << png;
    ++shown;
  }
  if (run("/usr/bin/python3 -c 'import matplotlib'").status == 0) {
    for (const char* fig : {"figures/table1/mc_nees.png", "figures/table2/mc_nees.png",
                            "figures/indoor_vs_map/replay_trajectory.png", "figures/cost/cost.png"})
      EXPECT_NE(md.find(fig), std::string::npos) << fig;
    EXPECT_GE(shown, 8);
  }
  // The JSON of every study is beside the report.
  for (const char* f :
       {"json/table1.json", "json/table2.json", "json/table2-low-noise.json",
        "json/indoor.vs_map.json", "json/indoor.vs_truth.json", "json/indoor-mc.json",
        "json/table1.seed4.json", "json/cost.json", "json/observability.json"})
    EXPECT_TRUE(fs::exists(out_ + "/" + f)) << f;
  // A section whose dataset is absent says so instead of failing.
  if (!datasetAvailable("victoria_park_raw")) {
    EXPECT_NE(md.find("Raw log: not measurable here"), std::string::npos);
  }
}

TEST_F(Report, TheCommittedQuickReportMatchesWhatTheCodePrints) {
  ASSERT_EQ(status_, 0) << output_;
  if (!datasetAvailable("mrclam7") || !datasetAvailable("victoria_park_raw") ||
      !datasetAvailable("victoria_park_isam")) {
    GTEST_SKIP() << "the committed report was made with the datasets";
  }
  const std::string committed = readFile(sourceDir() + "/docs/report-quick/README.md");
  ASSERT_FALSE(committed.empty());
  const std::vector<std::string> a = lines(masked(committed)), b = lines(masked(readme()));
  for (std::size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
    const std::string la = i < a.size() ? a[i] : "<end>", lb = i < b.size() ? b[i] : "<end>";
    ASSERT_EQ(la, lb) << "docs/report-quick/README.md differs from a fresh `tools/ocslam-report"
                         " --quick` at line "
                      << i + 1 << " of the masked text; regenerate it (docs/report.md)";
  }
  // Every figure the committed report shows is committed too.
  const std::regex image(R"(!\[[^\]]*\]\(([^)]+)\))");
  for (std::sregex_iterator it(committed.begin(), committed.end(), image), end; it != end; ++it)
    EXPECT_TRUE(fs::exists(sourceDir() + "/docs/report-quick/" + (*it)[1].str())) << (*it)[1];
}

TEST(ReportTool, AnswersHelpAndVersionAndRefusesAFolderThatIsNotAReport) {
  RunResult r = run(reportTool() + " --version");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.rfind("ocslam-report ", 0), 0u) << r.output;
  r = run(reportTool() + " --help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("--quick"), std::string::npos);
  TempDir dir;
  writeFile(dir / "notes.txt", "mine\n");
  r = run(reportTool() + " --quick --out '" + dir.path() + "' --bin '" + buildDir() + "'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("not an ocslam report"), std::string::npos) << r.output;
  EXPECT_EQ(readFile(dir / "notes.txt"), "mine\n");
  r = run(reportTool() + " --quick --out '" + (dir / "x") + "' --only nothing");
  EXPECT_EQ(r.status, 2) << r.output;
  r = run(reportTool() + " --quick --out '" + (dir / "x") + "' --bin '" + dir.path() + "'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("no ocslam apps"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "x"));
}

TEST(ReportTool, AbsentDatasetsAreReportedInTheirSectionsAndTheReportGoesOn) {
  TempDir dir;
  fs::create_directory(dir / "no-datasets");
  const RunResult r =
      run(reportTool() + " --quick -q --only mrclam,victoria,observability" + " --datasets '" +
          (dir / "no-datasets") + "' --out '" + (dir / "report") + "' --bin '" + buildDir() + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string md = readFile(dir / "report/README.md");
  EXPECT_NE(md.find("Not measurable here: no mrclam7 or mrclam1"), std::string::npos) << md;
  EXPECT_NE(md.find("Raw log: not measurable here: no victoria_park_raw"), std::string::npos);
  EXPECT_NE(md.find("Graph: not measurable here: no victoria_park_isam"), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(readFile(dir / "report/report.json"));
  std::map<std::string, std::string> verdict;
  for (const auto& c : j.at("claims")) verdict[c.at("id")] = c.at("verdict");
  for (const char* id : {"C10", "C13", "C14", "C1", "C9"})
    EXPECT_EQ(verdict[id], "not measurable here") << id;
  EXPECT_EQ(verdict["C18"], "holds");  // the observability study ran
}

TEST(ReportTool, AnInterruptLeavesNoReportAndNoTemporary) {
  TempDir dir;
  const std::string out = dir / "report";
  const std::string cmd = "exec " + reportTool() + " --quick -q --only table1 --out '" + out +
                          "' --bin '" + buildDir() + "' > '" + (dir / "log") + "' 2>&1";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wait until the study is under way, then interrupt: its temporary folder exists and the
  // first app has been started (the runner logs the command line before it starts it).
  bool started = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!started && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    for (const auto& e : fs::directory_iterator(dir.path())) {
      if (e.path().filename().string().rfind(".report.tmp-", 0) != 0) continue;
      const fs::path log = e.path() / "logs" / "table1.log";
      std::error_code ec;
      started = started || (fs::exists(log, ec) && fs::file_size(log, ec) > 0 && !ec);
    }
  }
  ASSERT_TRUE(started) << readFile(dir / "log");
  ::kill(pid, SIGINT);
  int st = 0;
  ::waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st)) << readFile(dir / "log");
  // Either interrupted (130, nothing written) or finished before the signal (0, whole report).
  if (WEXITSTATUS(st) == 130) {
    EXPECT_FALSE(fs::exists(out));
    EXPECT_NE(readFile(dir / "log").find("no report written"), std::string::npos);
  } else {
    EXPECT_EQ(WEXITSTATUS(st), 0) << readFile(dir / "log");
    EXPECT_TRUE(fs::exists(out + "/README.md"));
  }
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

}  // namespace
