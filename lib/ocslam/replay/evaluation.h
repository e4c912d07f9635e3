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
  int failure_step = -1;  ///< first step whose state failed the health checks (-1: none)
  std::string failure_reason;
};

/// Replays `recording` through the estimator `name`, scoring every step against `reference`
/// (nullptr: the recording's TRUTH when it has one, else no scoring). The state's health is
/// checked after every step (cheap checks) and fully every `health_interval` steps (-1:
/// options.health_interval) and at the last step (estimators::checkStateHealth); at the first
/// failure scoring stops, the failure is reported and the run counts as unscored.
///
/// A recording whose observations carry no landmark ids (Victoria Park raw) is associated by
/// an association::DataAssociator with `association` options (defaults when nullptr).
EstimatorRun runAndScore(const core::Recording& recording, const std::string& name,
                         const estimators::EstimatorOptions& options,
                         const eval::Reference* reference = nullptr, int health_interval = -1,
                         const association::AssociatorOptions* association = nullptr);

/// True if any observation of the recording has no landmark id.
bool needsAssociation(const core::Recording& recording);

/// Writes the per-step robot estimates (t, x, y, phi, the 6 entries of the upper triangle of
/// the 3x3 covariance, and the reference pose, errors and NEES when scored; empty fields at
/// steps without a reference) as CSV, atomically.
void writeTrajectoryCsv(const std::string& path, const EstimatorRun& run,
                        const eval::Reference* reference);

/// The estimator's final map as CSV: id,x,y,P_xx,P_xy,P_yy (docs/outputs.md).
void writeLandmarksCsv(const std::string& path, const EstimatorRun& run);
/// The reference's landmarks as CSV: id,x,y,scored (1 if the metrics score it).
void writeReferenceLandmarksCsv(const std::string& path, const eval::Reference& reference);

/// `dir`/<estimator>.tum (TUM: t x y 0 0 0 qz qw) and `dir`/<estimator>.pose2d (t x y phi and
/// the 3x3 covariance), one line per step (io/trajectory_writer.h).
void writeTrajectoryTum(const std::string& dir, const EstimatorRun& run);
/// `dir`/reference.tum and reference.pose2d (zero covariance) at the steps with a reference
/// pose; only for references with headings (truth, MAP): GPS has none, so nothing is written.
/// Returns whether it wrote them.
bool writeReferenceTum(const std::string& dir, const core::Recording& recording,
                       const eval::Reference& reference);

}  // namespace ocslam::replay
