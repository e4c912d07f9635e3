#pragma once
// The Ceres fallback of the incremental smoother's batch step (docs/estimators.md,
// "Incremental smoothing (isam-like)", "Relinearisation policy"): where Gauss-Newton fails,
// Levenberg-Marquardt by Ceres on the graph's mirrored problem, with the lateral-sigma
// continuation of the batch MAP (batch/map_continuation.h), single-threaded.
// Internal to batch/isam_like*.cpp.

#include "ocslam/batch/isam_graph.h"
#include "ocslam/batch/isam_like_options.h"

namespace ocslam::batch {

/// Solves the graph's problem from its current estimate (storage) in place; the stiff sigma
/// is back at options.lateral_sigma afterwards. True if the last stage converged.
bool solveByCeres(IsamGraph* graph, const IsamLikeOptions& options);

}  // namespace ocslam::batch
