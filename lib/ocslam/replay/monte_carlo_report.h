#pragma once
// What a Monte-Carlo study prints and writes (docs/outputs.md): the table rows, the heading,
// the summary JSON and the per-step curves. Shared by ocslam-montecarlo and
// `ocslam-table --merge`, so a merged study prints exactly what one unsharded run prints.

#include <cstdint>
#include <nlohmann/json.hpp>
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

/// The summary JSON: scenario, seed and map_seed from `study` (the partial-result "study"
/// object, docs/sharding.md), runs, reference, poses, wall_time_s, threads and the filters.
nlohmann::json monteCarloJson(const nlohmann::json& study, const MonteCarloResult& result,
                              int threads);

/// DIR/<estimator>_curves.csv: step,t,position_rmse_m,heading_rmse_rad,pose_nees,
/// landmark_rmse_m,landmark_nees (RMSE over runs and mean NEES per step).
void writeMonteCarloCurves(const std::string& dir, const MonteCarloResult& result);

}  // namespace ocslam::replay
