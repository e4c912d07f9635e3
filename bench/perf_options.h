#pragma once
// ocslam-perf's options (parsed in bench/ocslam_perf.cpp), read by its three benchmarks
// (perf_victoria, perf_scaling, perf_memory) and by its JSON writer (perf_json).

#include <string>
#include <vector>

namespace ocslam::perf {

/// The command line of ocslam-perf (defaults: the full study of docs/performance.md).
struct Options {
  std::string dataset;
  int rounds = 7;
  int scaling_rounds = 3;
  std::vector<int> landmarks = {50, 100, 200, 400, 800, 1600};
  double batch_s = 0.04;
  double full_budget_s = 90.0;
  double vp_full_budget_s = 150.0;
  bool victoria = true, scaling = true, memory = true, vp_full = true;
  std::string json;  ///< --json FILE: the figures of the table, machine-readable
};

/// The printed verdict of a target: "yes" or "NO".
inline const char* met(bool ok) { return ok ? "yes" : "NO"; }

}  // namespace ocslam::perf
