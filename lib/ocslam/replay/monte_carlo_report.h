#pragma once
// What a Monte-Carlo study prints (docs/outputs.md): the table rows and the heading (its files
// are written by output/monte_carlo_files.h). Shared by ocslam-montecarlo and
// `ocslam-table --merge`, so a merged study prints exactly what one unsharded run prints.

#include <cstdint>
#include <string>
#include <vector>

#include "ocslam/eval/report.h"
#include "ocslam/replay/monte_carlo.h"

namespace ocslam::replay {

/// One row per estimator: the Monte-Carlo averages, total CPU time, counters, failed runs.
std::vector<eval::EstimatorReport> monteCarloRows(const MonteCarloResult& result);

/// "<title>: M Monte-Carlo runs, seed S (wall W s)".
std::string monteCarloHeading(const std::string& title, int runs, std::uint64_t seed,
                              double wall_time_s);

}  // namespace ocslam::replay
