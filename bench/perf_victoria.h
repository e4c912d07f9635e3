#pragma once
// ocslam-perf section 1, Victoria Park (iSAM graph): estimator-loop thread CPU time of every
// constant-size estimator, median of interleaved rounds, beside the O(n^2) lower bound (the
// bare rank-2 covariance downdates at the state sizes of the real updates, timed in the same
// rounds), each estimator's distance from it, the UKF / Std-EKF ratios, and what replay()'s
// per-step clock reads add.

#include <cstddef>
#include <map>
#include <string>

#include "perf_memory.h"
#include "perf_options.h"

namespace ocslam::perf {

/// Section 1's figures: the recording's counts, medians per estimator (seconds), the bound.
struct VictoriaResult {
  bool ok = false;
  std::size_t poses = 0, landmarks = 0, measurements = 0;
  int updates = 0, initializations = 0, max_n = 0;
  double load_wall_s = 0;
  std::map<std::string, double> loop_s, replay_s;
  double bound_s = 0, eigen_lower_s = 0, eigen_mirror_s = 0, null_replay_s = 0, clock_read_s = 0;
};

/// Loads the graph, warms up and runs opt.rounds interleaved rounds (the order rotates).
VictoriaResult runVictoria(const Options& opt);

/// Section 1 of the table; the full-state UKF's row comes from the memory child's replay.
void printVictoria(const VictoriaResult& v, const MemoryReport& mem, const Options& opt);

}  // namespace ocslam::perf
