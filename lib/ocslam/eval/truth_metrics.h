#pragma once
// Error statistics against a reference (the truth of a simulation): per-step squared errors and
// NEES of one run, their summaries, and the Monte-Carlo averages of the paper's Tables I-II.
//   Errors are reference minus estimate, heading error wrapped (docs/conventions.md, "Metrics").
//   NEES = e^T P^-1 e with the estimator's own covariance block (Bar-Shalom et al.).
//   One run: RMSE = sqrt(mean over poses of the squared error); NEES = mean over poses;
//     landmarks: per pose, the mean over the landmarks mapped at that pose, then over poses.
//   Monte-Carlo: per-pose RMSE over runs, then the mean over poses; NEES over runs and poses.
//   Predicted sigma: the estimator's own counterpart of an RMSE, averaged the same way from its
//     covariance instead of the squared error: position trace(P_xy), heading P_phiphi.

#include <Eigen/Core>
#include <map>
#include <vector>

#include "ocslam/core/pose2.h"
#include "ocslam/estimators/slam_state.h"
#include "ocslam/eval/exact_sum.h"
#include "ocslam/eval/reference.h"

namespace ocslam::eval {

/// Per-step errors of one run. Landmark entries are NaN-free; lm_count[k] = 0 means no scored
/// landmark was mapped at step k.
struct PerStepErrors {
  std::vector<char> valid;  ///< 1 where the step has a reference pose
  std::vector<double> position_sq, heading_sq, pose_nees;
  /// The estimator's own variances: trace of its robot-position block, its heading variance.
  std::vector<double> position_var, heading_var;
  std::vector<double> landmark_sq, landmark_nees;  ///< means over the scored mapped landmarks
  std::vector<int> landmark_count;
  std::size_t size() const { return position_sq.size(); }
};

/// The metrics of the paper's tables.
struct ErrorSummary {
  double robot_position_rmse_m = 0, robot_heading_rmse_rad = 0, robot_pose_nees = 0;
  double landmark_position_rmse_m = 0, landmark_position_nees = 0;
  /// What the estimator's covariance predicts the robot RMSEs to be (averaged like them).
  double robot_position_sigma_m = 0, robot_heading_sigma_rad = 0;
  bool has_landmarks = false;
  bool has_heading = true;  ///< false when the reference has positions only (GPS)
  std::size_t scored_steps = 0;
};

/// Scores a state against a Reference after each step: pose errors where the reference has a
/// pose, landmark errors for the reference's scored landmarks that the state has mapped.
class ReferenceScorer {
 public:
  explicit ReferenceScorer(const Reference& reference);
  void score(int step, const estimators::SlamState& state);
  const PerStepErrors& errors() const { return errors_; }

 private:
  const Reference& ref_;
  std::vector<int> ids_;
  PerStepErrors errors_;
};

/// Robot-pose errors of one step: squared position and heading error, and NEES.
void poseErrors(const core::Pose2& truth, const core::Pose2& est, const Eigen::Matrix3d& P,
                double* position_sq, double* heading_sq, double* nees);

/// One run's summary (sqrt of time means, predicted sigmas too; NEES time means).
ErrorSummary summarizeRun(const PerStepErrors& e);

/// Monte-Carlo accumulation over runs of equal length. The per-step sums over runs are exact
/// (ExactSum), so the result depends only on the set of runs added, not on their order or on
/// how they were split between accumulators that are merged afterwards (shards).
class MonteCarloAccumulator {
 public:
  void add(const PerStepErrors& run);
  /// Adds every run `other` has seen (runs of the same length; throws std::invalid_argument).
  void merge(const MonteCarloAccumulator& other);
  ErrorSummary summary() const;
  int runs() const { return runs_; }
  /// Per-step curves: RMSE over runs and mean NEES over runs.
  std::vector<double> positionRmse() const;
  std::vector<double> headingRmse() const;
  std::vector<double> poseNees() const;
  std::vector<double> landmarkRmse() const;
  std::vector<double> landmarkNees() const;
  /// Per-step predicted sigmas: sqrt of the mean over runs of the estimator's own variance.
  std::vector<double> positionSigma() const;
  std::vector<double> headingSigma() const;

  /// The sufficient statistics: the run count and, per step, the exact sums over runs and the
  /// number of runs with a scored landmark mapped (what a partial result holds, docs/sharding.md;
  /// its JSON is output/accumulator_json.h).
  struct Sums {
    int runs = 0;
    std::vector<ExactSum> position_sq, heading_sq, pose_nees, landmark_sq, landmark_nees,
        position_var, heading_var;
    std::vector<int> landmark_runs;
  };
  Sums sums() const;
  /// The accumulator whose statistics are `sums` (none when sums.runs is 0). Throws
  /// std::invalid_argument unless every per-step series has one entry per step and the landmark
  /// run counts are within [0, runs].
  static MonteCarloAccumulator fromSums(Sums sums);

 private:
  int runs_ = 0;
  std::vector<ExactSum> pos_sq_, head_sq_, nees_, lm_sq_, lm_nees_, pos_var_, head_var_;
  std::vector<int> lm_runs_;
};

}  // namespace ocslam::eval
