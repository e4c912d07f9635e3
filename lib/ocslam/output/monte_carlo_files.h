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

/// One run's record: run, seed, the five metrics (null when failed), failed, diverged.
nlohmann::json runRecordJson(const replay::RunRecord& r);
/// Adds to an estimator's entry: per_run, diverged_runs, divergence_rule, median / p05 / p95 /
/// max of the five metrics over the runs that did not fail, mean_without_diverged, and
/// consistency (the ANEES interval, the share of steps inside it, the verdict).
void addRunStatistics(const replay::MonteCarloEstimatorResult& e, nlohmann::json* entry);

/// DIR/<estimator>_curves.csv: step,t,position_rmse_m,heading_rmse_rad,pose_nees,
/// landmark_rmse_m,landmark_nees (RMSE over runs and mean NEES per step).
void writeMonteCarloCurves(const std::string& dir, const replay::MonteCarloResult& result);

}  // namespace ocslam::output
