#pragma once
// ocslam-perf section 3, peak memory: a fresh child process (this executable with
// --memory-child) replays Victoria Park through every estimator (the full-state UKF too, within
// its budget) and reports getrusage's ru_maxrss after each; its full-state UKF time is the
// Victoria Park figure of that estimator (section 1).

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "perf_options.h"

namespace ocslam::perf {

/// The child: replays every estimator, reporting "rss" and "cpu" lines on stdout.
int memoryChild(const Options& opt);

/// What the child reported (peak RSS in MiB, replay() CPU seconds).
struct MemoryReport {
  bool ok = false;
  double rss_exec = 0, rss_loaded = 0;
  std::vector<std::pair<std::string, double>> rss_after;  // peak after each estimator
  std::map<std::string, double> cpu;
  std::map<std::string, std::string> status;  // "done N" or "stopped K"
};

/// Runs the child and reads its report (ok = false when it failed).
MemoryReport runMemoryChild(const Options& opt);

/// Section 3 of the table.
void printMemory(const MemoryReport& mem);

}  // namespace ocslam::perf
