#pragma once
// What ocslam-replay writes (docs/outputs.md): the result JSON (a "version" field, the input's
// description, the reference and one object per estimator), the per-step CSVs and final maps
// of --out-dir, and the TUM / pose2d trajectories of --tum. Every file is written atomically
// (io::AtomicFile).

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "ocslam/core/recording.h"
#include "ocslam/eval/reference.h"
#include "ocslam/eval/report.h"
#include "ocslam/replay/evaluation.h"

namespace ocslam::output {

/// {"name":..., "robot_position_rmse_m":..., ...} for one estimator (null where not scored):
/// every part of the report it has (a single run's outcome, the association, the counters, the
/// alignment; docs/outputs.md).
nlohmann::json estimatorJson(const eval::EstimatorReport& r);

/// The estimator's work counters and, for one that reports a CPU split, association_cpu_s and
/// incremental_cpu_s after them: the JSON's `counters` and what ocslam-replay -v prints.
std::vector<std::pair<std::string, double>> workCounters(const eval::WorkReport& w);

/// The root object of ocslam-replay --json. `reference` nullptr: not scored ("reference": null).
nlohmann::json replayJson(const std::string& input, const std::string& format_name,
                          const core::Recording& recording, const eval::Reference* reference,
                          const std::vector<replay::EstimatorRun>& runs);

/// Writes `j` as indented JSON and a newline, atomically.
void writeJson(const std::string& path, const nlohmann::json& j);

/// Writes the per-step robot estimates (t, x, y, phi, the 6 entries of the upper triangle of
/// the 3x3 covariance, and the reference pose, errors and NEES when scored; empty fields at
/// steps without a reference) as CSV.
void writeTrajectoryCsv(const std::string& path, const replay::EstimatorRun& run,
                        const eval::Reference* reference);
/// The estimator's final map as CSV: id,x,y,P_xx,P_xy,P_yy.
void writeLandmarksCsv(const std::string& path, const replay::EstimatorRun& run);
/// The reference's landmarks as CSV: id,x,y,scored (1 if the metrics score it).
void writeReferenceLandmarksCsv(const std::string& path, const eval::Reference& reference);
/// `dir`/<estimator>.csv and <estimator>_landmarks.csv of every run, and
/// reference_landmarks.csv when the reference has landmarks.
void writeReplayCsvs(const std::string& dir, const std::vector<replay::EstimatorRun>& runs,
                     const eval::Reference* reference);

/// `dir`/<estimator>.tum (TUM: t x y 0 0 0 qz qw) and `dir`/<estimator>.pose2d (t x y phi and
/// the 3x3 covariance), one line per step (trajectory_files.h).
void writeTrajectoryTum(const std::string& dir, const replay::EstimatorRun& run);
/// `dir`/reference.tum and reference.pose2d (zero covariance) at the steps with a reference
/// pose; only for references with headings (truth, MAP): GPS has none, so nothing is written.
/// Returns whether it wrote them.
bool writeReferenceTum(const std::string& dir, const core::Recording& recording,
                       const eval::Reference& reference);

}  // namespace ocslam::output
