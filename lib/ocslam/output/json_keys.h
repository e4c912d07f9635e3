#pragma once
// The JSON keys of ocslam's own result files (docs/outputs.md), spelled once: the writers
// (replay_files, monte_carlo_files, monte_carlo_partial) and the readers (result_table,
// monte_carlo_partial) use these constants, so a renamed key cannot split writer and reader.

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

}  // namespace ocslam::output::keys
