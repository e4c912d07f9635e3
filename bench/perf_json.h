#pragma once
// ocslam-perf --json: the figures of its three sections in one file (docs/performance.md).

#include <string>
#include <vector>

#include "perf_memory.h"
#include "perf_options.h"
#include "perf_scaling.h"
#include "perf_victoria.h"

namespace ocslam::perf {

/// The figures of sections 1-3 as printed, seconds per call; a section left out (opt) is absent.
void writeJson(const std::string& path, const VictoriaResult& v, const MemoryReport& mem,
               const std::vector<ScalingPoint>& pts, const Options& opt);

}  // namespace ocslam::perf
