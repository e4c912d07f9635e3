#pragma once
// DataAssociator: measurement-to-landmark correspondences for recordings whose observations
// carry none (landmark_id = -1, e.g. the raw Victoria Park tree detections), for any estimator
// (docs/association.md).
//
// One call per frame (the observations of one pose), against the estimator's own state:
//   1. Every mapped landmark j is linearised at the current estimate, the same way for every
//      estimator: z_hat_j = h(x_R, p_Lj), H_j = [H_R H_L] from MeasurementModel::jacobians, and
//      S_ij = H_j P_j H_j^T + R_i with P_j the 5 x 5 robot + landmark block. The squared
//      Mahalanobis distance of observation i to landmark j is d2_ij = nu_ij^T S_ij^-1 nu_ij.
//   2. Pairing: (i, j) is individually compatible when d2_ij <= chi2(m, gate_probability)
//      (steps 1 and 2 give the association/frame_linearization.h of the frame).
//      kNearestNeighbour takes the compatible pairs by increasing d2, each observation and each
//      landmark at most once (mutual exclusion). kJointCompatibility runs JCBB over the frame
//      (association/jcbb.h): the hypothesis with the most pairings whose joint innovation
//      passes chi2(m * pairings, gate_probability), ties broken by the smaller joint d2; frames
//      with more than jcbb_max_observations candidate observations, or whose search exceeds
//      jcbb_max_nodes, fall back to nearest neighbour.
//   3. An unpaired observation whose d2 to EVERY mapped landmark exceeds
//      chi2(m, new_landmark_probability) is a newcomer; any other unpaired one is ambiguous and
//      dropped.
//   4. Provisional rule (association/candidate_tracker.h): a newcomer is not put into the
//      filter. It is compared with the landmark candidates, tracked outside the filter: a
//      candidate is a position (the inverse model at the robot estimate of each sighting, fused
//      by information weighting) with a covariance from the measurement noise only,
//      P = G_z R G_z^T (over a few frames the robot's error is common to all sightings). A
//      newcomer within chi2(2, gate_probability) of a candidate (and within
//      candidate_max_distance, if set) is one more sighting of it; otherwise it starts a new
//      candidate. A candidate with `confirmations` sightings within `provisional_window` frames
//      becomes a landmark: its LATEST sighting gets a fresh id (0, 1, 2, ..., never reused), so
//      the filter initialises the landmark from that observation. The earlier sightings are
//      never given to the filter. A candidate that is not confirmed within the window is
//      dropped and counted as clutter.
//
// associate() keeps the frame's size and order: it sets landmark_id to the landmark's id for
// matched and newly confirmed observations and to -1 for every dropped one (ambiguous,
// provisional); any id the frame carried before is overwritten. New landmarks need an
// invertible measurement model (range-bearing, Cartesian); associate() throws
// std::invalid_argument for any other. The per-frame path reuses member buffers.

#include <Eigen/Core>
#include <vector>

#include "ocslam/association/associator_options.h"
#include "ocslam/association/candidate_tracker.h"
#include "ocslam/association/frame_linearization.h"
#include "ocslam/association/jcbb.h"
#include "ocslam/core/measurement_model.h"
#include "ocslam/core/recording.h"
#include "ocslam/core/types.h"
#include "ocslam/estimators/frame_prediction.h"
#include "ocslam/estimators/slam_state.h"

namespace ocslam::association {

class DataAssociator {
 public:
  /// Throws std::invalid_argument for options out of range.
  explicit DataAssociator(AssociatorOptions options = {});

  /// Forgets the candidates, restarts the ids at 0 and zeroes the counters (call with the
  /// estimator's reset).
  void reset();

  /// Associates one frame against `state` (the estimator's state at the frame's pose, before
  /// its updates); see the file comment for what it does to `frame`.
  void associate(const estimators::SlamState& state, const core::MeasurementModel& model,
                 std::vector<core::Observation>& frame);

  /// Ids of the mapped landmarks the frame would be paired with (nearest neighbour, no
  /// candidates, no counters) against the estimator's prediction of the state at the frame's
  /// pose (estimators::Estimator::predictNextFrame): a guess of the next pose's landmarks
  /// before propagating (the OC-EKF's propagation needs them).
  void predictIds(const estimators::FramePrediction& next, const core::MeasurementModel& model,
                  const std::vector<core::Observation>& frame, std::vector<int>* ids);

  const AssociatorOptions& options() const { return options_; }
  /// The counters of the pairing and of the candidate tracker, together.
  AssociatorCounters counters() const;
  /// One decision per observation of the last associate() call.
  const std::vector<Decision>& decisions() const { return decisions_; }
  /// Candidates currently tracked.
  int candidateCount() const { return static_cast<int>(tracker_.candidates().size()); }
  /// The id the next confirmed landmark gets (= landmarks created so far).
  int nextId() const { return tracker_.nextId(); }

 private:
  /// Steps 1 and 2 of the file comment: lin_ (its slots) against `robot`.
  void linearizeLandmarks(const estimators::SlamState& state, const core::MeasurementModel& model,
                          const estimators::RobotPrediction& robot);
  /// min_d2_ and the individually compatible pairings (lin_.compatible, sorted).
  void computeDistances(const core::MeasurementModel& model,
                        const std::vector<core::Observation>& frame);
  void pairNearestNeighbour(int landmarks);
  double threshold(int dof) const { return gate_by_dof_[dof]; }

  AssociatorOptions options_;  ///< first: checked before the parts are built from it
  Jcbb jcbb_;
  CandidateTracker tracker_;
  /// The pairing's counters (the candidate tracker keeps its own; counters() adds them).
  AssociatorCounters counters_;
  std::vector<Decision> decisions_;
  double gate_by_dof_[kMaxMeasurementDim + 1] = {};    ///< chi2(dof, gate_probability)
  double new_threshold_[kMaxMeasurementDim + 1] = {};  ///< chi2(dof, new_landmark_probability)

  // Per-frame workspace (reused).
  FrameLinearization lin_;
  std::vector<double> min_d2_;
  std::vector<int> pairing_;  ///< per observation: the paired slot or -1
  std::vector<char> slot_taken_;
  std::vector<int> newcomers_;
};

}  // namespace ocslam::association
