// Hostile inputs (docs/reliability.md). The malformed-input corpus tests/corpus/<format>/
// (cases.tsv lists every case with the file, the line and the text its message must have) is run
// through ocslam-replay the way a user meets it: every case is one process spawn (about 10 ms;
// about 190 cases, so every case is spawned, none is checked only in-process). Each malformed
// case must exit with status 2, print "CASE_PATH:LINE: ..." (CASE_PATH: for a whole-file
// problem) with what was expected, create no output and leave no temporary file; each
// legitimate variant (CRLF, comments, trailing white space, no final newline) must load. A line
// of several megabytes is generated at run time for every format (never committed).
//
// The JSON readers of ocslam-table have corpora too (results: ocslam-table RESULT..., partial:
// ocslam-table --merge PARTIAL...). A case there is a file or a folder of files given together;
// a message must also stay short (fuzz/json_fuzz.h), and a value of several megabytes is
// generated at run time instead of the long line.
//
// The mutation test calls the loaders in-process instead (fuzz/loader_fuzz.h, the promise the
// libFuzzer targets check): thousands of deterministic mutations of the corpus, each of which
// must either load into valid data or be rejected with core::InputError naming a line of its file.
// This file holds the app-tier cases (tests/README.md); the topic's other tiers are in
// malformed_inputs_test.cpp.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "../fuzz/loader_fuzz.h"
#include "malformed_inputs_fixtures.h"
#include "test_support.h"
namespace ocslam {
namespace {

std::string quote(const std::string& s) { return "'" + s + "'"; }

/// The files under `dir` (recursively), to show that nothing was added or left behind.
std::set<std::string> listing(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir)) names.insert(e.path().string());
  return names;
}

/// The command a user would type: the case is the input, or for reference files the reference
/// to score a small valid corner log against; for the JSON targets, ocslam-table's inputs.
std::string replayCommand(Target t, const std::string& input, const std::string& json) {
  if (fuzz::isJsonTarget(t)) {
    std::string cmd = appPath("ocslam-table") + " -q" +
                      (t == Target::kPartial ? " --merge --json " : " --table-format json --out ") +
                      quote(json);
    for (const std::string& f : jsonCaseFiles(input)) cmd += " " + quote(f);
    return cmd;
  }
  const std::string app = appPath("ocslam-replay") + " -q --filters std-ekf --json " + quote(json);
  if (t == Target::kReference)
    return app + " --input " + quote(corpusDir(t) + "/input.clog") +
           " --format corner-log --reference " + quote(input);
  return app + " --input " + quote(input) + " --format " + fuzz::targetName(t);
}

/// True when a line of `output` starts with `prefix` and contains `expect`.
bool hasMessage(const std::string& output, const std::string& prefix, const std::string& expect) {
  std::stringstream ss(output);
  for (std::string line; std::getline(ss, line);)
    if (line.compare(0, prefix.size(), prefix) == 0 && line.find(expect) != std::string::npos)
      return true;
  return false;
}

/// The longest line of `output` once every occurrence of `dir` (the inputs' folder) is removed.
std::size_t longestLineWithout(const std::string& output, const std::string& dir) {
  std::size_t longest = 0;
  std::stringstream ss(output);
  for (std::string line; std::getline(ss, line);) {
    for (std::size_t at; (at = line.find(dir)) != std::string::npos;) line.erase(at, dir.size());
    longest = std::max(longest, line.size());
  }
  return longest;
}

/// Runs one malformed input through the app: exit 2, the message, no output, no temporary;
/// for the JSON readers, no line of the output longer than their bound (paths aside).
void expectRejected(Target t, const std::string& input, const std::string& prefix,
                    const std::string& expect) {
  TempDir out;
  const auto r = run(replayCommand(t, input, out / "result.json"));
  EXPECT_EQ(r.status, 2) << r.output.substr(0, 2000);
  EXPECT_TRUE(hasMessage(r.output, prefix, expect))
      << "expected a line starting with '" << prefix << "' containing '" << expect << "', got:\n"
      << r.output.substr(0, 2000);
  if (fuzz::isJsonTarget(t)) {
    EXPECT_LT(longestLineWithout(r.output, fs::path(input).parent_path().string()),
              fuzz::kMaxJsonMessageChars)
        << r.output.substr(0, 2000);
  }
  EXPECT_TRUE(listing(out.path()).empty()) << "the output folder is not empty";
}

std::string messagePrefix(const std::string& path, const std::string& line) {
  return line == "0" ? path + ": " : path + ":" + line + ": ";
}

TEST_P(Corpus, EveryMalformedCaseExitsTwoNamingFileLineAndWhatWasExpected) {
  const Target t = GetParam();
  const std::string dir = corpusDir(t);
  const std::set<std::string> before = listing(dir);
  for (const Case& c : readManifest(t)) {
    if (c.ok()) continue;
    SCOPED_TRACE(c.name);
    const std::string input = dir + "/" + c.name;
    const std::string named = c.file == "." ? input : input + "/" + c.file;
    expectRejected(t, input, messagePrefix(named, c.line), c.expect);
  }
  EXPECT_EQ(listing(dir), before) << "the corpus folder changed (a temporary file left?)";
}

TEST_P(Corpus, LegitimateVariantsLoad) {
  const Target t = GetParam();
  for (const Case& c : readManifest(t)) {
    if (!c.ok()) continue;
    SCOPED_TRACE(c.name);
    TempDir out;
    const auto r = run(replayCommand(t, corpusDir(t) + "/" + c.name, out / "result.json"));
    ASSERT_EQ(r.status, 0) << r.output;
    const auto j = nlohmann::json::parse(readFile(out / "result.json"));
    std::ostringstream counts;
    if (t == Target::kResults)
      counts << "results=" << j["results"].get<int>() << " rows=" << j["rows"].size();
    else if (t == Target::kPartial)
      counts << "runs=" << j["runs"].get<int>() << " filters=" << j["filters"].size();
    else
      counts << "poses=" << j["poses"].get<int>()
             << " measurements=" << j["measurements"].get<int>();
    EXPECT_EQ(counts.str(), c.expect);
    EXPECT_EQ(listing(out.path()).size(), 1u) << "a temporary file was left next to the output";
  }
}

/// A copy of the first legitimate variant of the format with line 2 of `file` (the case itself
/// for single-file formats) replaced by a line of `bytes` bytes; returns the path of that file.
std::string withLongLine(Target t, const TempDir& dir, std::size_t bytes, std::string* input) {
  const std::vector<Case> cases = readManifest(t);
  const auto ok = std::find_if(cases.begin(), cases.end(), [](const Case& c) { return c.ok(); });
  EXPECT_NE(ok, cases.end());
  const std::string src = corpusDir(t) + "/" + ok->name;
  std::string file;
  if (isFolderFormat(t)) {
    *input = dir / "case";
    fs::copy(src, *input);
    file = *input + "/" + (t == Target::kMrclam ? "Robot1_Measurement.dat" : "vp_laser_trees.txt");
  } else {
    *input = file = dir / "case.txt";
    fs::copy_file(src, file);
  }
  std::string text = readFile(file);
  const std::size_t first = text.find('\n') + 1, second = text.find('\n', first);
  std::string line = "1 ";
  line.append(bytes, '7');
  text.replace(first, second - first, line);
  writeFile(file, text);
  return file;
}

TEST_P(Corpus, ALineOfSeveralMegabytesIsRejected) {
  const Target t = GetParam();
  TempDir dir;
  if (fuzz::isJsonTarget(t)) {  // JSON has no line limit: a number of 3 MB digits, not echoed
    const std::vector<Case> cases = readManifest(t);
    const auto ok = std::find_if(cases.begin(), cases.end(), [&](const Case& c) {
      return c.ok() && !fs::is_directory(corpusDir(t) + "/" + c.name);
    });
    ASSERT_NE(ok, cases.end());
    std::string text = readFile(corpusDir(t) + "/" + ok->name);
    text.insert(text.find('{') + 1, "\"huge\": 1" + std::string(3 << 20, '7') + ",");
    writeFile(dir / "case.json", text);
    expectRejected(t, dir / "case.json", dir / "case.json: ", "number overflow");
    return;
  }
  std::string input;
  const std::string file = withLongLine(t, dir, 3 << 20, &input);
  ASSERT_GT(fs::file_size(file), 3u << 20);
  expectRejected(t, input, file + ":2: ", "line is longer than 1048576 bytes");
}

INSTANTIATE_TEST_SUITE_P(Formats, Corpus, ::testing::ValuesIn(fuzz::kTargets),
                         [](const ::testing::TestParamInfo<Target>& info) {
                           std::string name = fuzz::targetName(info.param);
                           name.erase(std::remove(name.begin(), name.end(), '-'), name.end());
                           return name;
                         });

// ---- format detection (no --format) ----------------------------------------------------------

TEST(FormatDetection, UndetectableInputsNameThePathAndWhatWasExpected) {
  TempDir dir;
  writeFile(dir / "empty.txt", "");
  writeFile(dir / "csv.txt", "# exported\nt,x,y\n1,2,3\n");
  fs::create_directories(dir / "folder");
  writeFile(dir / "folder/notes.txt", "nothing a loader knows\n");
  const struct {
    std::string input, prefix, expect;
  } cases[] = {
      {dir / "empty.txt",
       dir / "empty.txt:1: ", "expected 'FORMAT corner-log 1', ODOMETRY, LANDMARK or"},
      {dir / "csv.txt", dir / "csv.txt:2: ",
       "(expected FORMAT corner-log 1, ODOMETRY, LANDMARK or a g2o VERTEX_/EDGE_ record)"},
      {dir / "folder", dir / "folder: ", "expected Barcodes.dat for MRCLAM or vp_laser_trees.txt"},
      {dir / "missing.clog", dir / "missing.clog: ", "cannot open the file for reading"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.input);
    TempDir out;
    const auto r = run(appPath("ocslam-replay") + " -q --input " + quote(c.input) + " --json " +
                       quote(out / "result.json"));
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_TRUE(hasMessage(r.output, c.prefix, c.expect)) << r.output;
    EXPECT_TRUE(listing(out.path()).empty());
  }
}
}  // namespace

}  // namespace ocslam
