#pragma once
// What a Monte-Carlo study writes (docs/outputs.md): the summary JSON and the per-step
// curves. Shared by ocslam-montecarlo and `ocslam-table --merge`, so a merged study writes
// exactly what one unsharded run writes. (The table rows and heading are
// replay/monte_carlo_report.h.)

#include <nlohmann/json.hpp>
#include <string>

#include "ocslam/replay/monte_carlo.h"

namespace ocslam::output {

/// The summary JSON: version, scenario, seed and map_seed from `study` (the partial-result
/// "study" object, docs/sharding.md), runs, reference, poses, wall_time_s, threads and the
/// filters.
nlohmann::json monteCarloJson(const nlohmann::json& study, const replay::MonteCarloResult& result,
                              int threads);

/// DIR/<estimator>_curves.csv: step,t,position_rmse_m,heading_rmse_rad,pose_nees,
/// landmark_rmse_m,landmark_nees (RMSE over runs and mean NEES per step).
void writeMonteCarloCurves(const std::string& dir, const replay::MonteCarloResult& result);

}  // namespace ocslam::output
