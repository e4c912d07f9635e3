#pragma once
// The helpers shared by the tiers of determinism_*test.cpp (tests/README.md).

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "ocslam/io/corner_log.h"
#include "ocslam/sim/simulator.h"
#include "test_support.h"
namespace ocslam {
namespace {

namespace fs = std::filesystem;
using testing::appPath;
using testing::readFile;
using testing::run;
using testing::TempDir;

/// The text without the lines that hold a "cpu_time_s" field (JSON written with one key a line).
inline std::string withoutCpuTimeLines(const std::string& text) {
  std::string out;
  std::size_t b = 0;
  while (b < text.size()) {
    std::size_t e = text.find('\n', b);
    e = e == std::string::npos ? text.size() : e + 1;
    const std::string line = text.substr(b, e - b);
    if (line.find("\"cpu_time_s\"") == std::string::npos) out += line;
    b = e;
  }
  return out;
}

/// The files of `dir` and their bytes.
inline std::map<std::string, std::string> contents(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(dir))
    files[e.path().filename().string()] = readFile(e.path().string());
  return files;
}
}  // namespace

}  // namespace ocslam
