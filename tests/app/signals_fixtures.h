#pragma once
// The helpers shared by the tiers of signals_*test.cpp (tests/README.md).

#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "ocslam/app/app_main.h"
#include "ocslam/io/atomic_file.h"
#include "test_support.h"
namespace ocslam {
namespace {

namespace fs = std::filesystem;
using testing::appPath;
using testing::readFile;
using testing::TempDir;

inline std::vector<std::string> entries(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    names.push_back(fs::relative(e.path(), dir).string());
  std::sort(names.begin(), names.end());
  return names;
}
}  // namespace

}  // namespace ocslam
