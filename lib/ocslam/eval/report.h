#pragma once
// Reports like the paper's Tables I-IV: one column per estimator, one row per metric, total
// CPU time last. The same figures as JSON: output/replay_files.h (schema in docs/outputs.md).

#include <string>
#include <utility>
#include <vector>

#include "ocslam/core/pose2.h"
#include "ocslam/eval/alignment.h"
#include "ocslam/eval/truth_metrics.h"

namespace ocslam::eval {

/// One estimator's line in a report.
struct EstimatorReport {
  std::string name;
  bool scored = false;  ///< errors are available (a reference exists)
  ErrorSummary errors;
  double cpu_time_s = 0;
  core::Pose2 final_pose = core::Pose2::Zero();
  long long outliers_rejected = 0;
  long long cholesky_jitters = 0;
  int landmarks_mapped = -1;  ///< -1: not applicable (Monte-Carlo summaries)
  int failure_step = -1;      ///< first step that failed the numerical health checks
  std::string failure_reason;
  int failed_runs = 0;  ///< Monte-Carlo: runs with a numerical failure (left out)
  /// A single run: the share of its scored steps whose pose NEES lies inside the two-sided 95 %
  /// band of chi-square(3) (eval::shareInsideChiSquareBand); -1 when not computed.
  double pose_nees_in_band_fraction = -1;
  /// Monte-Carlo statistics beyond the mean (replay/monte_carlo_report.h).
  bool has_run_statistics = false;
  double median_pose_nees = 0;       ///< median over runs of the per-run pose NEES
  int diverged_runs = 0;             ///< runs meeting eval::hasDiverged (kept in the means)
  double anees_inside_fraction = 0;  ///< share of steps whose pose ANEES is in its 95 % interval
  bool consistent = false;           ///< eval::aneesVerdict on the pose
  /// Data association (recordings without landmark ids): sightings matched to mapped
  /// landmarks, dropped as ambiguous, and provisional candidates dropped as clutter.
  bool associated = false;
  long long associated_matched = 0, associated_ambiguous = 0, associated_clutter = 0;
  /// The alignment applied before scoring (eval/alignment.h): "none", "se2" or "first-pose",
  /// and the fitted motion from the estimate's frame to the reference's.
  std::string alignment = "none";
  Se2Transform alignment_transform;
  /// The estimator's own work counters (estimators::Estimator::workCounters), in its order.
  std::vector<std::pair<std::string, double>> work_counters;
};

/// The human table. `title` is printed above it.
std::string formatTable(const std::string& title, const std::vector<EstimatorReport>& rows);

}  // namespace ocslam::eval
