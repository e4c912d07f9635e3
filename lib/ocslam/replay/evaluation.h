#pragma once
// Runs an estimator over a recording and scores it against the recording's truth: the piece
// ocslam-replay and ocslam-montecarlo share. (Its files are written by output/replay_files.h.)

#include <string>
#include <vector>

#include "ocslam/core/recording.h"
#include "ocslam/estimators/estimator.h"
#include "ocslam/eval/alignment.h"
#include "ocslam/eval/report.h"
#include "ocslam/eval/truth_metrics.h"
#include "ocslam/replay/replay_engine.h"

namespace ocslam::replay {

struct EstimatorRun {
  ReplayResult result;
  eval::PerStepErrors errors;  ///< empty when the recording has no truth
  eval::EstimatorReport report;
  int failure_step = -1;  ///< first step whose state failed the health checks (-1: none)
  std::string failure_reason;
};

/// Replays `recording` through the estimator `name`, scoring every step against `reference`
/// (nullptr: the recording's TRUTH when it has one, else no scoring). The state's health is
/// checked after every step (cheap checks) and fully every `health_interval` steps (-1:
/// options.health_interval) and at the last step (estimators::checkStateHealth); at the first
/// failure scoring stops, the failure is reported and the run counts as unscored.
///
/// With `align` other than kNone (and a reference), the estimator runs twice: the first run's
/// trajectory gives the alignment (eval/alignment.h), the second is scored against the
/// reference moved by its inverse; report.alignment holds it.
///
/// A recording whose observations carry no landmark ids (Victoria Park raw) is associated by
/// an association::DataAssociator with `association` options (defaults when nullptr).
EstimatorRun runAndScore(const core::Recording& recording, const std::string& name,
                         const estimators::EstimatorOptions& options,
                         const eval::Reference* reference = nullptr, int health_interval = -1,
                         const association::AssociatorOptions* association = nullptr,
                         eval::AlignmentMode align = eval::AlignmentMode::kNone);

/// True if any observation of the recording has no landmark id.
bool needsAssociation(const core::Recording& recording);

}  // namespace ocslam::replay
