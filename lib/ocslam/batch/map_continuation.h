#pragma once
// The continuation on the stiff lateral sigma (docs/map.md, "Continuation on the stiff sigma"),
// one implementation for the batch MAP solve (map_problem.cpp) and the re-solves of the
// incremental smoother (isam_like.cpp). A rank-2 motion model's odometry factors read one shared
// stiff sigma for the direction no control noise reaches (batch/factors.h, OdometryFactor);
// solving first with a soft sigma and tightening it stage by stage, each stage warm-started from
// the previous one, reaches the stiff optimum in a few iterations per stage.
// Internal: it includes Ceres, a private dependency of the library, so only the library's own
// .cpp files (and the tests, which link Ceres) include it.

#include <ceres/ceres.h>

#include <cstddef>
#include <functional>
#include <vector>

namespace ocslam::batch {

/// The stiff sigmas of the stages, in order. With a degenerate direction: start, start / step,
/// start / step^2, ... while above `last`, then `last` itself (the last stage). Without one (a
/// full-rank model, e.g. relative-pose odometry): `last` alone. Needs step > 1 and last > 0
/// (MapOptions and IsamLikeOptions are validated for that).
std::vector<double> lateralSigmaSchedule(bool any_degenerate, double start, double step,
                                         double last);

/// Optional observers of the stages (either may be empty).
struct ContinuationHooks {
  /// Before stage `stage`'s solve, once *stiff_sigma holds its sigma.
  std::function<void(std::size_t stage, double sigma)> before_stage;
  /// After stage `stage`'s solve, with its summary.
  std::function<void(std::size_t stage, double sigma, const ceres::Solver::Summary&)> after_stage;
};

/// One ceres::Solve of `problem` with `options` per stage of `schedule` (non-empty), *stiff_sigma
/// set to the stage's sigma before it. Stops after the first stage whose solution is not usable.
/// Returns the summary of the last stage run; *stiff_sigma keeps that stage's sigma.
ceres::Solver::Summary solveContinuation(const ceres::Solver::Options& options,
                                         ceres::Problem* problem,
                                         const std::vector<double>& schedule, double* stiff_sigma,
                                         const ContinuationHooks& hooks = {});

}  // namespace ocslam::batch
