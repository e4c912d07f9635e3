#pragma once
// The JSON keys of ocslam's own result files (docs/outputs.md), spelled once: the writers
// (replay_files, monte_carlo_files, monte_carlo_partial, accumulator_json, map_files,
// observability_files, paired_files) and the readers (result_table, monte_carlo_partial,
// accumulator_json, paired_files) use these constants, so a renamed key cannot split writer and
// reader.

namespace ocslam::output::keys {

// The root object of ocslam-replay --json and ocslam-montecarlo --json.
inline constexpr const char* kVersion = "version";  ///< the writing ocslam's version
inline constexpr const char* kInput = "input";
inline constexpr const char* kFormat = "format";
inline constexpr const char* kScenario = "scenario";
inline constexpr const char* kReference = "reference";
inline constexpr const char* kPoses = "poses";
inline constexpr const char* kLandmarks = "landmarks";
inline constexpr const char* kMeasurements = "measurements";
inline constexpr const char* kRuns = "runs";
inline constexpr const char* kSeed = "seed";
inline constexpr const char* kMapSeed = "map_seed";
inline constexpr const char* kWallTime = "wall_time_s";
inline constexpr const char* kThreads = "threads";
inline constexpr const char* kFilters = "filters";

// One entry of "filters".
inline constexpr const char* kName = "name";
inline constexpr const char* kPositionRmse = "robot_position_rmse_m";
inline constexpr const char* kHeadingRmse = "robot_heading_rmse_rad";
inline constexpr const char* kPoseNees = "robot_pose_nees";
/// The estimator's own predicted counterparts of the two robot RMSEs (eval::ErrorSummary).
inline constexpr const char* kPositionSigma = "robot_position_sigma_m";
inline constexpr const char* kHeadingSigma = "robot_heading_sigma_rad";
inline constexpr const char* kScoredPoses = "scored_poses";
inline constexpr const char* kLandmarkRmse = "landmark_position_rmse_m";
inline constexpr const char* kLandmarkNees = "landmark_position_nees";
inline constexpr const char* kCpuTime = "cpu_time_s";
inline constexpr const char* kCpuTimePerRun = "cpu_time_per_run_s";
inline constexpr const char* kFinalPose = "final_pose";
inline constexpr const char* kOutliersRejected = "outliers_rejected";
inline constexpr const char* kCholeskyJitters = "cholesky_jitters";
inline constexpr const char* kAssociation = "association";
inline constexpr const char* kWorkCounters = "counters";
inline constexpr const char* kFailure = "failure";
inline constexpr const char* kFailedRuns = "failed_runs";
inline constexpr const char* kLandmarksMapped = "landmarks_mapped";
// Inside "association" (eval::AssociationReport).
inline constexpr const char* kAssociationMatched = "matched";
inline constexpr const char* kAssociationAmbiguous = "ambiguous_dropped";
inline constexpr const char* kAssociationClutter = "clutter_dropped";
// Inside "counters", after the estimator's own: the split of its CPU time (eval::CpuBreakdown).
inline constexpr const char* kAssociationCpu = "association_cpu_s";
inline constexpr const char* kIncrementalCpu = "incremental_cpu_s";
// Inside "failure" (eval::RunOutcome).
inline constexpr const char* kFailureStep = "step";
inline constexpr const char* kFailureReason = "reason";
// "alignment" {"mode", and unless "none" "theta_rad", "translation_m"} (eval::AlignmentReport).
inline constexpr const char* kAlignment = "alignment";
inline constexpr const char* kAlignmentMode = "mode";
inline constexpr const char* kAlignmentTheta = "theta_rad";
inline constexpr const char* kAlignmentTranslation = "translation_m";

// The statistics of a Monte-Carlo study beyond the mean (docs/outputs.md).
inline constexpr const char* kPoseNeesInBand = "pose_nees_in_95_band_fraction";
inline constexpr const char* kPerRun = "per_run";
inline constexpr const char* kRun = "run";
inline constexpr const char* kFailed = "failed";
inline constexpr const char* kDiverged = "diverged";
inline constexpr const char* kDivergedRuns = "diverged_runs";
inline constexpr const char* kDivergenceRule = "divergence_rule";
inline constexpr const char* kMedian = "median";
inline constexpr const char* kP05 = "p05";
inline constexpr const char* kP95 = "p95";
inline constexpr const char* kMax = "max";
inline constexpr const char* kMeanWithoutDiverged = "mean_without_diverged";
inline constexpr const char* kConsistency = "consistency";
inline constexpr const char* kAneesInterval = "anees_95_interval";
inline constexpr const char* kAneesInsideFraction = "anees_steps_inside_fraction";
inline constexpr const char* kConsistent = "consistent";
inline constexpr const char* kLandmarkAneesInterval = "landmark_anees_95_interval";
inline constexpr const char* kLandmarkAneesInsideFraction = "landmark_anees_steps_inside_fraction";
inline constexpr const char* kAccumulatorWithoutDiverged = "accumulator_without_diverged";

// The partial result of a sharded Monte-Carlo study (docs/sharding.md).
inline constexpr const char* kPartialFormat = "ocslam-montecarlo-partial";  ///< its "format"
inline constexpr int kPartialVersion = 3;                                   ///< its "version"
inline constexpr const char* kStudy = "study";
inline constexpr const char* kTitle = "title";
inline constexpr const char* kShard = "shard";
inline constexpr const char* kShardIndex = "index";
inline constexpr const char* kShardCount = "count";
inline constexpr const char* kFirstRun = "first_run";
inline constexpr const char* kStepTimes = "step_times";
inline constexpr const char* kAccumulator = "accumulator";

// An accumulator's sufficient statistics (output/accumulator_json.h, docs/sharding.md): "runs"
// (kRuns), "steps", "sums" {one array of exact sums per series}, "landmark_runs"; a sum is its
// partials, or {"partials", "special"} for an infinite or NaN one.
inline constexpr const char* kAccumulatorSteps = "steps";
inline constexpr const char* kAccumulatorSums = "sums";
inline constexpr const char* kAccumulatorLandmarkRuns = "landmark_runs";
inline constexpr const char* kSumPositionSq = "position_sq";
inline constexpr const char* kSumHeadingSq = "heading_sq";
inline constexpr const char* kSumPoseNees = "pose_nees";
inline constexpr const char* kSumLandmarkSq = "landmark_sq";
inline constexpr const char* kSumLandmarkNees = "landmark_nees";
inline constexpr const char* kSumPositionVar = "position_var";
inline constexpr const char* kSumHeadingVar = "heading_var";
inline constexpr const char* kSumPartials = "partials";
inline constexpr const char* kSumSpecial = "special";

// ocslam-map --json (output/map_files.h; also "version", "input", "format", "poses",
// "landmarks").
inline constexpr const char* kMapSolver = "solver";
inline constexpr const char* kMapInit = "init";
inline constexpr const char* kMapIterations = "iterations";
inline constexpr const char* kMapInitialCost = "initial_cost";
inline constexpr const char* kMapFinalCost = "final_cost";
inline constexpr const char* kMapNormalisedChi2 = "normalised_chi2";
inline constexpr const char* kMapConverged = "converged";
inline constexpr const char* kMapUsable = "usable";
inline constexpr const char* kMapSolveTime = "solve_time_s";
inline constexpr const char* kMapTruthError = "truth_error";
// Its "truth_error" (eval::ReferenceTruthError; also "poses", "landmarks", and "theta_rad",
// "translation_m" in its "se2_alignment").
inline constexpr const char* kTruthPositionRmse = "position_rmse_m";
inline constexpr const char* kTruthHeadingRmse = "heading_rmse_rad";
inline constexpr const char* kTruthLandmarkRmse = "landmark_rmse_m";
inline constexpr const char* kTruthSe2Alignment = "se2_alignment";
inline constexpr const char* kTruthAlignedPositionRmse = "aligned_position_rmse_m";
inline constexpr const char* kTruthAlignedHeadingRmse = "aligned_heading_rmse_rad";
inline constexpr const char* kTruthAlignedLandmarkRmse = "aligned_landmark_rmse_m";

// ocslam-observability --json (output/observability_files.h; also "version", "input", "poses").
inline constexpr const char* kObservabilityHasTruth = "has_truth";
inline constexpr const char* kObservabilityRows = "rows";
// One of its "rows" (also "failure").
inline constexpr const char* kObservabilityStep = "step";
inline constexpr const char* kObservabilityEstimator = "estimator";
inline constexpr const char* kObservabilityStateDim = "state_dim";
inline constexpr const char* kObservabilityNullspaceDim = "nullspace_dim";
inline constexpr const char* kObservabilityTolerance = "relative_tolerance";
inline constexpr const char* kObservabilitySmallest = "smallest_relative_singular_values";
inline constexpr const char* kObservabilityLargest = "largest_singular_value";
inline constexpr const char* kObservabilityAngleToTrue = "angle_to_true_rad";
inline constexpr const char* kObservabilityWeakest3AngleToTrue = "weakest3_angle_to_true_rad";

// The MRCLAM robot of a replay result (app/input.h): with "input", what ocslam-table --compare
// pairs replays by.
inline constexpr const char* kRobot = "robot";

// ocslam-table --compare (output/paired_files.h): the derived per-run metrics, and one record of
// its --json.
inline constexpr const char* kPoseNeesLogDistance = "robot_pose_nees_log_distance";
inline constexpr const char* kLandmarkNeesLogDistance = "landmark_position_nees_log_distance";
inline constexpr const char* kPairedA = "a";
inline constexpr const char* kPairedB = "b";
inline constexpr const char* kPairedMetric = "metric";
inline constexpr const char* kPairedCount = "n";
inline constexpr const char* kPairedWins = "wins";
inline constexpr const char* kPairedLosses = "losses";
inline constexpr const char* kPairedTies = "ties";
inline constexpr const char* kPairedFailedA = "failed_a";
inline constexpr const char* kPairedFailedB = "failed_b";
inline constexpr const char* kPairedEstimate = "estimate";
inline constexpr const char* kPairedCiLow = "ci_low";
inline constexpr const char* kPairedCiHigh = "ci_high";
inline constexpr const char* kPairedConfidence = "confidence";
inline constexpr const char* kPairedSignP = "sign_p";
inline constexpr const char* kPairedWilcoxonP = "wilcoxon_p";
inline constexpr const char* kPairedWilcoxonMethod = "wilcoxon_method";

}  // namespace ocslam::output::keys
