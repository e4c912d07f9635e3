#pragma once
// The helpers shared by the tiers of malformed_inputs_*test.cpp (tests/README.md).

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

inline std::string corpusDir(Target t) {
  return testing::sourceDir() + "/tests/corpus/" + fuzz::targetName(t);
}

inline bool isFolderFormat(Target t) { return t == Target::kVictoriaRaw || t == Target::kMrclam; }

/// The files of a JSON case: the case itself, or the files of a case folder in name order.
inline std::vector<std::string> jsonCaseFiles(const std::string& input) {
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

inline std::vector<Case> readManifest(Target t) {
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

class Corpus : public ::testing::TestWithParam<Target> {};
}  // namespace

}  // namespace ocslam
