#pragma once
// Runs an estimator over a recording and scores it against a reference: the piece ocslam-replay
// and ocslam-montecarlo share. (Its files are written by output/replay_files.h.)

#include <string>
#include <vector>

#include "ocslam/association/associator_options.h"
#include "ocslam/core/recording.h"
#include "ocslam/estimators/estimator.h"
#include "ocslam/eval/alignment.h"
#include "ocslam/eval/reference.h"
#include "ocslam/eval/report.h"
#include "ocslam/eval/truth_metrics.h"
#include "ocslam/replay/replay_engine.h"

namespace ocslam::replay {

struct EstimatorRun {
  ReplayResult result;
  eval::PerStepErrors errors;  ///< empty when the recording has no truth
  eval::EstimatorReport report;
  /// The run's failure, as in report.run: the first step whose state failed the health checks
  /// (-1: none), and why.
  int failure_step = -1;
  std::string failure_reason;
};

/// What runAndScore runs and how it scores.
struct EvaluationOptions {
  estimators::EstimatorOptions estimator;
  /// The reference to score against (not owned); nullptr: the recording's TRUTH when it has one,
  /// else no scoring.
  const eval::Reference* reference = nullptr;
  /// Full state health check every this many steps (-1: estimator.health_interval).
  int health_interval = -1;
  /// The associator's options for a recording whose observations carry no landmark ids.
  association::AssociatorOptions association;
  /// Align the estimate to the reference before scoring (eval/alignment.h; needs a reference).
  eval::AlignmentMode align = eval::AlignmentMode::kNone;
};

/// Replays `recording` through the estimator `name` once, scoring every step against the
/// reference. The state's health is checked after every step (cheap checks) and fully every
/// health_interval steps and at the last step (estimators::checkStateHealth); at the first
/// failure scoring stops, the failure is reported and the run counts as unscored.
///
/// Without alignment each step is scored as it is reached. With `align` other than kNone (and a
/// reference), the alignment (eval/alignment.h) is fitted on the whole trajectory, which only
/// the end of the run knows: until then every step keeps what the scorer reads (the robot pose
/// and covariance, and the means and covariances of the reference's landmarks the state has
/// mapped; docs/outputs.md, "Alignment", gives the memory), and at the end the kept steps are
/// scored against the reference moved by the alignment's inverse; report.alignment holds it.
///
/// A recording whose observations carry no landmark ids (Victoria Park raw) is associated by
/// an association::DataAssociator with options.association.
EstimatorRun runAndScore(const core::Recording& recording, const std::string& name,
                         const EvaluationOptions& options = {});

/// True if any observation of the recording has no landmark id.
bool needsAssociation(const core::Recording& recording);

}  // namespace ocslam::replay
