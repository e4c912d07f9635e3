#pragma once
// Helpers shared by the test suites: where the sources, the apps and the datasets are, and
// small utilities for running an app and reading files.

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace ocslam::testing {

inline std::string sourceDir() { return OCSLAM_SOURCE_DIR; }
inline std::string appPath(const std::string& app) {
  return std::string(OCSLAM_BIN_DIR) + "/" + app;
}

/// The datasets folder: $OCSLAM_DATASETS if set, else the CMake cache value.
inline std::string datasetsDir() {
  const char* env = std::getenv("OCSLAM_DATASETS");
  return env && *env ? std::string(env) : std::string(OCSLAM_DATASETS_DEFAULT);
}

inline bool datasetAvailable(const std::string& rel) {
  return std::filesystem::exists(datasetsDir() + "/" + rel);
}

/// A fresh empty temporary directory, removed by the destructor.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "ocslam-test-XXXXXX").string();
    path_ = ::mkdtemp(tmpl.data());
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string operator/(const std::string& name) const { return path_ + "/" + name; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

inline std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void writeFile(const std::string& path, const std::string& content) {
  std::ofstream(path, std::ios::binary) << content;
}

struct RunResult {
  int status = -1;
  std::string output;  ///< stdout and stderr together
};

/// Runs a shell command line, capturing its output and exit status.
inline RunResult run(const std::string& cmd) {
  RunResult r;
  const std::string full = cmd + " 2>&1";
  FILE* p = ::popen(full.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

}  // namespace ocslam::testing
