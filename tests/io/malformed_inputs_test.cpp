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
// This file holds the unit-tier cases (tests/README.md); the topic's other tiers are in
// malformed_inputs_app_test.cpp.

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

/// The malformed cases a corpus must have at least.
std::size_t minimumMalformed(Target t) { return fuzz::isJsonTarget(t) ? 15 : 30; }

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
}  // namespace

}  // namespace ocslam
