#include "ocslam/batch/isam_ceres_fallback.h"

#include <ceres/ceres.h>

#include "ocslam/batch/map_continuation.h"

namespace ocslam::batch {

namespace {

/// Ceres' function, gradient and parameter tolerances: MapOptions' defaults, so that the
/// fallback reaches the batch MAP as batch::solveMap does (batch/map_problem.h).
constexpr double kCeresTolerance = 1e-12;

}  // namespace

bool solveByCeres(IsamGraph* graph, const IsamLikeOptions& options) {
  IsamGraph& g = *graph;
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  so.max_num_iterations = options.full_iterations;
  so.num_threads = 1;
  so.function_tolerance = kCeresTolerance;
  so.gradient_tolerance = kCeresTolerance;
  so.parameter_tolerance = kCeresTolerance;
  so.logging_type = ceres::SILENT;
  const ceres::Solver::Summary summary =
      solveContinuation(so, g.problem.get(),
                        lateralSigmaSchedule(g.any_degenerate, options.lateral_sigma_start,
                                             options.lateral_sigma_step, options.lateral_sigma),
                        &g.stiff_sigma);
  g.stiff_sigma = options.lateral_sigma;
  return summary.termination_type == ceres::CONVERGENCE;
}

}  // namespace ocslam::batch
