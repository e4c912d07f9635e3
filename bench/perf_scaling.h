#pragma once
// ocslam-perf section 2, scaling: synthetic states with M landmarks (n = 3 + 2M), time per
// propagation and per update, fitted exponents against n, and the full-state UKF over the
// Std-UKF at every M its time budget reaches.

#include <map>
#include <string>
#include <vector>

#include "perf_options.h"

namespace ocslam::perf {

/// One landmark count M of section 2: seconds per call by estimator (the full-state UKF only
/// where its budget reached).
struct ScalingPoint {
  int M = 0, n = 0;
  std::map<std::string, double> prop_s, upd_s;  // per call
  double bound_s = 0;                           // one rank-2 downdate at n
  bool full = false;
  double full_setup_s = 0;
};

/// Every M of opt.landmarks in order, opt.scaling_rounds interleaved rounds each.
std::vector<ScalingPoint> runScaling(const Options& opt);

/// Section 2 of the table.
void printScaling(const std::vector<ScalingPoint>& pts, const Options& opt);

}  // namespace ocslam::perf
