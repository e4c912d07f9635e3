#pragma once
// Reports like the paper's Tables I-IV: one column per estimator, one row per metric, total
// CPU time last. The same figures as JSON: output/replay_files.h (schema in docs/outputs.md).
// A line (EstimatorReport) is composed of parts, each filled by the piece that knows it: the
// accuracy against the reference, the work and CPU time, and, where they apply, the outcome of
// a single run, the Monte-Carlo statistics, the association's counts and the alignment.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ocslam/core/pose2.h"
#include "ocslam/estimators/estimator.h"
#include "ocslam/eval/alignment.h"
#include "ocslam/eval/truth_metrics.h"

namespace ocslam::eval {

/// How the estimate compares with the reference: a single run's errors (eval::summarizeRun) or
/// a study's Monte-Carlo means (eval::MonteCarloAccumulator::summary).
struct Accuracy {
  bool scored = false;  ///< errors are available (a reference exists, the run did not fail)
  ErrorSummary errors;
  /// A single run with headings: the share of its scored steps whose pose NEES lies inside the
  /// two-sided 95 % band of chi-square(3) (eval::shareInsideChiSquareBand).
  std::optional<double> pose_nees_in_band_fraction;
};

/// How a single run ended (a Monte-Carlo row has none: MonteCarloStatistics counts its runs).
struct RunOutcome {
  core::Pose2 final_pose = core::Pose2::Zero();
  int landmarks_mapped = 0;  ///< landmarks in the final map
  int failure_step = -1;     ///< first step that failed the numerical health checks (-1: none)
  std::string failure_reason;
  bool failed() const { return failure_step >= 0; }
};

/// The split of an estimator's CPU time (docs/performance.md): the parts it timed itself
/// (estimators::Estimator::cpuSplit), the association's, and what is left of its time after
/// both, its incremental work.
struct CpuBreakdown {
  estimators::CpuSplit estimator;
  double association_s = 0;
  double incremental_s = 0;
};

/// What the estimator spent and did.
struct WorkReport {
  double cpu_time_s = 0;  ///< thread CPU time of its calls (a study: the total over its runs)
  long long outliers_rejected = 0;
  long long cholesky_jitters = 0;
  /// Its own work counters (estimators::Estimator::workCounters), in its order.
  std::vector<std::pair<std::string, double>> counters;
  /// For an estimator that times parts of its work (the incremental smoother).
  std::optional<CpuBreakdown> cpu_split;
};

/// The data association of a recording without landmark ids: sightings matched to mapped
/// landmarks, dropped as ambiguous, and provisional candidates dropped as clutter
/// (association::AssociatorCounters).
struct AssociationReport {
  long long matched = 0, ambiguous_dropped = 0, clutter_dropped = 0;
};

/// The alignment applied before scoring (eval/alignment.h) and the fitted motion from the
/// estimate's frame to the reference's.
struct AlignmentReport {
  AlignmentMode mode = AlignmentMode::kNone;
  core::Se2d T_ref_est;  ///< the fit: estimate-frame coordinates into the reference frame
};

/// A Monte-Carlo row's statistics beyond the mean (replay/monte_carlo_report.h).
struct MonteCarloStatistics {
  int failed_runs = 0;               ///< runs with a numerical failure (left out)
  int diverged_runs = 0;             ///< runs meeting eval::hasDiverged (kept in the means)
  double median_pose_nees = 0;       ///< median over runs of the per-run pose NEES
  double anees_inside_fraction = 0;  ///< share of steps whose pose ANEES is in its 95 % interval
  bool consistent = false;           ///< eval::aneesVerdict on the pose
};

/// One estimator's line in a report: a single run (replay::runAndScore) or a Monte-Carlo study
/// (replay::monteCarloRows), composed of the parts above.
struct EstimatorReport {
  std::string name;
  Accuracy accuracy;
  WorkReport work;
  std::optional<RunOutcome> run;                    ///< a single run
  std::optional<MonteCarloStatistics> monte_carlo;  ///< a Monte-Carlo study
  std::optional<AssociationReport> association;     ///< a run that was associated
  AlignmentReport alignment;
};

/// The human table. `title` is printed above it.
std::string formatTable(const std::string& title, const std::vector<EstimatorReport>& rows);

}  // namespace ocslam::eval
