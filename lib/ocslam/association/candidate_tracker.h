#pragma once
// CandidateTracker: the provisional-landmark rule (step 4 of association/data_associator.h,
// docs/association.md "Provisional landmarks"). A newcomer (an observation far from every
// mapped landmark) is not put into the filter; it is compared with the candidates, tracked
// here, outside the filter:
//   - a newcomer's position is the inverse model (42) at the robot estimate, its covariance
//     from the measurement noise only, P = G_z R G_z^T with G_z = C(phi) (grad h(r))^-1;
//   - a newcomer within chi2(2, gate_probability) of a candidate, (p - p_c)^T (P + P_c)^-1
//     (p - p_c), and within candidate_max_distance if set, is one more sighting of it: the pairs
//     are taken by increasing distance, one sighting per candidate per frame, and the sighting
//     is fused into the candidate by information weighting;
//   - any other newcomer starts a candidate, unless it is a second detection, in the same
//     frame, of a candidate another newcomer extended or started: then it is ambiguous;
//   - a candidate with `confirmations` sightings within `provisional_window` frames becomes a
//     landmark: its LATEST sighting gets a fresh id (0, 1, 2, ..., never reused), so the
//     filter initialises the landmark from that observation; one not confirmed within the
//     window is dropped as clutter.
// The per-frame path reuses member buffers.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "ocslam/association/associator_options.h"
#include "ocslam/association/frame_linearization.h"
#include "ocslam/core/measurement_model.h"
#include "ocslam/core/pose2.h"
#include "ocslam/core/recording.h"

namespace ocslam::association {

struct CandidateCounters {
  std::int64_t new_landmarks = 0;        ///< candidates confirmed, each a new id
  std::int64_t candidates_started = 0;   ///< newcomers that started a candidate
  std::int64_t candidate_sightings = 0;  ///< newcomers that extended a candidate, not confirming
  std::int64_t clutter_dropped = 0;      ///< candidates that expired unconfirmed
  std::int64_t duplicates_dropped = 0;   ///< newcomers dropped as a candidate's second detection
};

class CandidateTracker {
 public:
  /// A landmark candidate: its fused position and covariance and its sightings so far.
  struct Candidate {
    Eigen::Vector2d p = Eigen::Vector2d::Zero();
    Eigen::Matrix2d P = Eigen::Matrix2d::Identity();
    int sightings = 0;
    std::int64_t first_frame = 0;  ///< the frame of its first sighting
    bool seen_this_frame = false;
  };

  /// Reads gate_probability, confirmations, provisional_window and candidate_max_distance
  /// (checked by DataAssociator).
  explicit CandidateTracker(const AssociatorOptions& options);

  /// Forgets the candidates, restarts the ids at 0 and zeroes the counters.
  void reset();

  /// One frame, observed from the robot estimate x_R (call once per frame, with or without
  /// newcomers: the frames count the windows). `newcomers` are indices into `frame`; each gets
  /// its decision in `decisions` (kNewLandmark with frame[i].landmark_id set to the new id,
  /// kProvisional, or kAmbiguous for a duplicate).
  void update(const core::Pose2& x_R, const core::MeasurementModel& model,
              const std::vector<int>& newcomers, std::vector<core::Observation>& frame,
              std::vector<Decision>& decisions);

  const CandidateCounters& counters() const { return counters_; }
  const std::vector<Candidate>& candidates() const { return candidates_; }
  /// The id the next confirmed landmark gets (= landmarks created so far).
  int nextId() const { return next_id_; }

 private:
  /// Drops the candidates whose provisional window has passed (clutter); clears seen_this_frame.
  void expire();
  /// newcomer_p_, newcomer_P_: each newcomer's position and measurement-noise covariance.
  void place(const core::Pose2& x_R, const core::MeasurementModel& model,
             const std::vector<core::Observation>& frame);
  /// Whether newcomer n may be a sighting of candidate c: within candidate_max_distance (if set)
  /// and d2 (then set) within chi2(2, gate_probability).
  bool fits(int n, const Candidate& c, double* d2) const;
  /// candidate_pairs_: the fitting (newcomer, existing candidate) pairs, by increasing d2.
  void pairWithCandidates();
  /// Fuses newcomers into candidates along candidate_pairs_, each newcomer and each candidate at
  /// most once (newcomer_state_); confirms the candidates with enough sightings (marked by
  /// sightings = -1) and returns whether there were any.
  bool extend(std::vector<core::Observation>& frame, std::vector<Decision>& decisions);
  /// The newcomers not fused start candidates (after the first `existing` ones), unless another
  /// newcomer of the frame took their candidate: then they are ambiguous.
  void start(int existing, std::vector<core::Observation>& frame, std::vector<Decision>& decisions);
  void confirm(core::Observation& obs, int index, std::vector<Decision>& decisions);

  int confirmations_;
  int provisional_window_;
  double max_distance_;
  double gate_;  ///< chi2(2, gate_probability)

  CandidateCounters counters_;
  int next_id_ = 0;
  std::int64_t frame_index_ = 0;
  std::vector<Candidate> candidates_;

  // Per-frame workspace (reused).
  const std::vector<int>* newcomers_ = nullptr;  ///< the frame's (valid during update())
  std::vector<char> newcomer_state_;
  std::vector<Eigen::Vector2d> newcomer_p_;
  std::vector<Eigen::Matrix2d> newcomer_P_;
  std::vector<Pairing> candidate_pairs_;
};

}  // namespace ocslam::association
