#pragma once
// Runs an estimator over a recording and scores it against the recording's truth: the piece
// ocslam-replay and ocslam-montecarlo share.

#include <string>
#include <vector>

#include "ocslam/core/recording.h"
#include "ocslam/estimators/estimator.h"
#include "ocslam/eval/report.h"
#include "ocslam/eval/truth_metrics.h"
#include "ocslam/replay/replay_engine.h"

namespace ocslam::replay {

struct EstimatorRun {
  ReplayResult result;
  eval::PerStepErrors errors;  ///< empty when the recording has no truth
  eval::EstimatorReport report;
};

/// Replays `recording` through the estimator `name`, scoring every step against TRUTH when the
/// recording has it (all landmarks with a true position are scored).
EstimatorRun runAndScore(const core::Recording& recording, const std::string& name,
                         const estimators::EstimatorOptions& options);

/// Writes the per-step robot estimates (t, x, y, phi, the 6 entries of the upper triangle of
/// the 3x3 covariance, and the errors/NEES when scored) as CSV, atomically.
void writeTrajectoryCsv(const std::string& path, const EstimatorRun& run,
                        const core::Recording& recording);

}  // namespace ocslam::replay
