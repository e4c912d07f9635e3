#pragma once
// What a Monte-Carlo study prints (docs/outputs.md): the table rows and the heading (its files
// are written by output/monte_carlo_files.h). Shared by ocslam-montecarlo and
// `ocslam-table --merge`, so a merged study prints exactly what one unsharded run prints.

#include <cstdint>
#include <string>
#include <vector>

#include "ocslam/eval/report.h"
#include "ocslam/eval/run_statistics.h"
#include "ocslam/replay/monte_carlo.h"

namespace ocslam::replay {

/// One row per estimator: the Monte-Carlo averages, total CPU time, counters, failed runs.
std::vector<eval::EstimatorReport> monteCarloRows(const MonteCarloResult& result);

/// The distribution over runs (the runs that did not fail) of each of the five metrics.
struct RunDistributions {
  eval::Distribution robot_position_rmse_m, robot_heading_rmse_rad, robot_pose_nees,
      landmark_position_rmse_m, landmark_position_nees;
};
RunDistributions runDistributions(const MonteCarloEstimatorResult& e);

/// The ANEES acceptance test of a study (eval::aneesVerdict) on its per-step mean NEES: the
/// robot pose (3 dof) and the landmarks (2 dof), over the runs that did not fail.
struct StudyVerdict {
  eval::ConsistencyVerdict pose, landmark;
};
StudyVerdict studyVerdict(const MonteCarloEstimatorResult& e);

/// "<title>: M Monte-Carlo runs, seed S (wall W s)".
std::string monteCarloHeading(const std::string& title, int runs, std::uint64_t seed,
                              double wall_time_s);

}  // namespace ocslam::replay
