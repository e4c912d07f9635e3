#pragma once
// ocslam-table --compare A,B (docs/cli.md, docs/statistics.md): the pairs of runs of two
// estimators read from ocslam's result files, and the comparison records of its --json
// (docs/outputs.md, "Paired comparisons").
//   Monte-Carlo results: each file's per_run records of A and B paired by run index, the files
//            pooled; a run with "failed": true is a failed run.
//   replay results: each file is one pair (one recording, and robot when the file names one),
//            a recording given twice is refused; a non-null "failure" is a failed run.
// The two kinds cannot be mixed. Every problem is a core::InputError naming the file.

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "ocslam/eval/paired_comparison.h"

namespace ocslam::output {

/// The metric keys derived from a per-run key: robot_pose_nees_log_distance = |ln(NEES / 3)|
/// and landmark_position_nees_log_distance = |ln(NEES / 2)| (the distance from consistency; 3
/// and 2 are the dimensions of a pose and a landmark).
struct DerivedMetric {
  const char* key;
  const char* from;  ///< the per-run key it is computed from
  double dof;
};
const std::vector<DerivedMetric>& derivedMetrics();

/// The pairs of (A, B) runs of `metric` (a per-run numeric key or a derived one) over the
/// results (path, parsed JSON). Throws core::InputError ("file: what was expected") for a file
/// that is not an ocslam result, lacks A or B, holds either twice, mixes kinds with the first
/// file, or has a run that did not fail without a finite number for the metric.
std::vector<eval::PairedSample> pairedSamples(
    const std::vector<std::pair<std::string, nlohmann::json>>& results, const std::string& a,
    const std::string& b, const std::string& metric);

/// One record of --compare --json: a, b, metric, n, wins, losses, ties, failed_a, failed_b,
/// estimate, ci_low, ci_high, confidence, sign_p, wilcoxon_p, wilcoxon_method ("exact" or
/// "normal"). An infinite estimate or bound is the string "inf" or "-inf"; an estimate of no
/// pairs is null.
nlohmann::json pairedComparisonJson(const std::string& a, const std::string& b,
                                    const std::string& metric, const eval::PairedComparison& c);

}  // namespace ocslam::output
