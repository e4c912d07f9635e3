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
#include "test_support.h"

namespace ocslam {
namespace {

namespace fs = std::filesystem;
using fuzz::Target;
using testing::appPath;
using testing::readFile;
using testing::run;
using testing::TempDir;
using testing::writeFile;

std::string corpusDir(Target t) {
  return testing::sourceDir() + "/tests/corpus/" + fuzz::targetName(t);
}

bool isFolderFormat(Target t) { return t == Target::kVictoriaRaw || t == Target::kMrclam; }

/// The malformed cases a corpus must have at least.
std::size_t minimumMalformed(Target t) { return fuzz::isJsonTarget(t) ? 15 : 30; }

/// The files of a JSON case: the case itself, or the files of a case folder in name order.
std::vector<std::string> jsonCaseFiles(const std::string& input) {
  if (!fs::is_directory(input)) return {input};
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(input)) files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

/// One row of cases.tsv.
struct Case {
  std::string name;    ///< file or folder in the corpus folder
  std::string file;    ///< file of a folder case the message names ("." for the case itself)
  std::string line;    ///< the line the message names, 0 for the whole file, "ok": must load
  std::string expect;  ///< text the message contains; for "ok": "poses=N measurements=M"
  bool ok() const { return line == "ok"; }
};

std::vector<Case> readManifest(Target t) {
  std::ifstream in(corpusDir(t) + "/cases.tsv");
  std::vector<Case> cases;
  std::string row;
  while (std::getline(in, row)) {
    if (row.empty() || row[0] == '#') continue;
    std::vector<std::string> f;
    std::stringstream ss(row);
    for (std::string field; std::getline(ss, field, '\t');) f.push_back(field);
    if (f.size() != 4) {
      ADD_FAILURE() << "cases.tsv row without 4 tab-separated fields: " << row;
      continue;
    }
    cases.push_back({f[0], f[1], f[2], f[3]});
  }
  return cases;
}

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

class Corpus : public ::testing::TestWithParam<Target> {};

TEST_P(Corpus, HasAtLeastThirtyMalformedCasesAndTheLegitimateVariants) {
  const std::vector<Case> cases = readManifest(GetParam());
  const auto ok = std::count_if(cases.begin(), cases.end(), [](const Case& c) { return c.ok(); });
  EXPECT_GE(static_cast<long>(cases.size()) - ok, static_cast<long>(minimumMalformed(GetParam())));
  EXPECT_GE(ok, 3);
  std::set<std::string> names;
  for (const Case& c : cases) {
    EXPECT_TRUE(names.insert(c.name).second) << "listed twice: " << c.name;
    EXPECT_TRUE(fs::exists(corpusDir(GetParam()) + "/" + c.name)) << c.name;
  }
  // Every file of the corpus folder is a listed case (or the manifest / the reference input).
  for (const auto& e : fs::directory_iterator(corpusDir(GetParam()))) {
    const std::string name = e.path().filename().string();
    if (name == "cases.tsv" || name == "input.clog") continue;
    EXPECT_TRUE(names.count(name)) << "not in cases.tsv: " << name;
  }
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

// ---- in-process: mutations of the corpus ---------------------------------------------------

/// Small deterministic mutator (the operations a fuzzer's first rounds use).
class Mutator {
 public:
  /// `json`: numbers also start after ':', ',' and '[' (JSON has no spaces between them).
  explicit Mutator(unsigned seed, bool json = false) : rng_(seed), json_(json) {}

  std::string mutate(std::string s) {
    const int rounds = 1 + static_cast<int>(pick(3));
    for (int i = 0; i < rounds; ++i) s = once(std::move(s));
    return s;
  }

 private:
  std::size_t pick(std::size_t n) { return n == 0 ? 0 : rng_() % n; }

  std::vector<std::string> lines(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    for (std::string l; std::getline(ss, l);) out.push_back(l + "\n");
    return out;
  }
  static std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& l : v) s += l;
    return s;
  }

  std::string once(std::string s) {
    static const char* const kTokens[] = {
        " ",       "\n",     "\r\n",  "#",    "-",    "0",          "-0",     "1e308",   "-1e308",
        "1e-307",  "4e-320", "nan",   "9e15", "-1",   "2147483647", "1e154",  "1e-154",  "3.1416",
        "-3.1416", "1.5708", "10001", "\t",   "\x01", "1e300",      "-1e300", "0.000001"};
    const std::size_t n = sizeof kTokens / sizeof kTokens[0];
    switch (pick(7)) {
      case 0:  // truncate
        return s.substr(0, pick(s.size() + 1));
      case 1:  // overwrite a byte
        if (!s.empty()) s[pick(s.size())] = kTokens[pick(n)][0];
        return s;
      case 2:  // insert a token
        return s.insert(pick(s.size() + 1), kTokens[pick(n)]);
      case 3: {  // replace a number-looking token
        std::vector<std::size_t> starts;
        for (std::size_t i = 0; i < s.size(); ++i)
          if ((i == 0 || s[i - 1] == ' ' || s[i - 1] == '\t' ||
               (json_ && (s[i - 1] == ':' || s[i - 1] == ',' || s[i - 1] == '['))) &&
              (std::isdigit(static_cast<unsigned char>(s[i])) || s[i] == '-'))
            starts.push_back(i);
        if (starts.empty()) return s;
        const std::size_t b = starts[pick(starts.size())];
        std::size_t e = b;
        while (e < s.size() && s[e] != ' ' && s[e] != '\t' && s[e] != '\n' && s[e] != '\r' &&
               !(json_ && (s[e] == ',' || s[e] == ']' || s[e] == '}')))
          ++e;
        return s.replace(b, e - b, kTokens[4 + pick(n - 4)]);
      }
      case 4: {  // delete a line
        auto v = lines(s);
        if (!v.empty()) v.erase(v.begin() + static_cast<long>(pick(v.size())));
        return join(v);
      }
      case 5: {  // duplicate a line
        auto v = lines(s);
        if (!v.empty()) {
          const std::size_t i = pick(v.size());
          v.insert(v.begin() + static_cast<long>(pick(v.size())), v[i]);
        }
        return join(v);
      }
      default: {  // swap two lines
        auto v = lines(s);
        if (v.size() > 1) std::swap(v[pick(v.size())], v[pick(v.size())]);
        return join(v);
      }
    }
  }

  std::mt19937 rng_;
  bool json_;
};

/// The seeds of one format: each case's file (folder formats: each file of each case folder,
/// prefixed with the byte that selects it, as the fuzz targets read their input; JSON targets:
/// the files of a case folder joined by form feeds, fuzz/json_fuzz.h).
std::vector<std::string> seeds(Target t) {
  std::vector<std::string> out;
  const std::string dir = corpusDir(t);
  for (const Case& c : readManifest(t)) {
    const std::string path = dir + "/" + c.name;
    if (fuzz::isJsonTarget(t)) {
      std::string joined;
      const std::vector<std::string> files = jsonCaseFiles(path);
      for (std::size_t i = 0; i < files.size(); ++i) joined += (i ? "\f" : "") + readFile(files[i]);
      out.push_back(joined);
      continue;
    }
    if (!isFolderFormat(t)) {
      if (fs::is_regular_file(path)) out.push_back(readFile(path));
      continue;
    }
    const auto& files = t == Target::kMrclam ? fuzz::mrclamFiles() : fuzz::victoriaRawFiles();
    for (std::size_t i = 0; i < files.size(); ++i)
      if (fs::exists(path + "/" + files[i].name))
        out.push_back(std::string(1, static_cast<char>(i)) + readFile(path + "/" + files[i].name));
  }
  return out;
}

std::string printable(const std::string& s) {
  std::string out;
  for (char c : s.substr(0, 600)) {
    if (c == '\n' || (c >= 0x20 && c < 0x7f)) {
      out += c;
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned char>(c));
      out += buf;
    }
  }
  return out;
}

TEST_P(Corpus, MutatedCasesLoadIntoValidDataOrThrowInputErrorOnly) {
  const Target t = GetParam();
  TempDir dir;
  fuzz::Workspace ws(dir.path());
  const std::vector<std::string> base = seeds(t);
  ASSERT_GE(base.size(), minimumMalformed(t));
  Mutator mutator(20240601u + static_cast<unsigned>(t), fuzz::isJsonTarget(t));
  int failures = 0;
  for (int i = 0; i < 3000 && failures < 5; ++i) {
    const std::size_t k = static_cast<std::size_t>(i) % base.size();
    const std::string input = i < static_cast<int>(base.size()) ? base[k] : mutator.mutate(base[k]);
    try {
      const std::string broken =
          fuzz::runInput(t, ws, reinterpret_cast<const std::uint8_t*>(input.data()), input.size());
      if (!broken.empty()) {
        ++failures;
        ADD_FAILURE() << broken << "\ninput:\n" << printable(input);
      }
    } catch (const std::exception& e) {
      ++failures;
      ADD_FAILURE() << "unexpected exception: " << e.what() << "\ninput:\n" << printable(input);
    }
  }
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
