#include "ocslam/batch/map_continuation.h"

namespace ocslam::batch {

std::vector<double> lateralSigmaSchedule(bool any_degenerate, double start, double step,
                                         double last) {
  std::vector<double> schedule;
  if (any_degenerate)
    for (double sigma = start; sigma > last; sigma /= step) schedule.push_back(sigma);
  schedule.push_back(last);
  return schedule;
}

ceres::Solver::Summary solveContinuation(const ceres::Solver::Options& options,
                                         ceres::Problem* problem,
                                         const std::vector<double>& schedule, double* stiff_sigma,
                                         const ContinuationHooks& hooks) {
  ceres::Solver::Summary summary;
  for (std::size_t stage = 0; stage < schedule.size(); ++stage) {
    *stiff_sigma = schedule[stage];
    if (hooks.before_stage) hooks.before_stage(stage, *stiff_sigma);
    ceres::Solve(options, problem, &summary);
    if (hooks.after_stage) hooks.after_stage(stage, *stiff_sigma, summary);
    if (!summary.IsSolutionUsable()) break;
  }
  return summary;
}

}  // namespace ocslam::batch
