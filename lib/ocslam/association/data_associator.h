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
//   2. Pairing: (i, j) is individually compatible when d2_ij <= chi2(m, gate_probability).
//      kNearestNeighbour takes the compatible pairs by increasing d2, each observation and each
//      landmark at most once (mutual exclusion). kJointCompatibility runs JCBB (Neira & Tardos,
//      IEEE T-RA 17(6), 2001) over the frame: the hypothesis with the most pairings whose joint
//      innovation (stacked over the pairings, with the full cross covariance) passes
//      chi2(m * pairings, gate_probability), ties broken by the smaller joint d2; frames with
//      more than jcbb_max_observations candidate observations, or whose search exceeds
//      jcbb_max_nodes, fall back to nearest neighbour.
//   3. An unpaired observation whose d2 to EVERY mapped landmark exceeds
//      chi2(m, new_landmark_probability) is a newcomer; any other unpaired one is ambiguous and
//      dropped.
//   4. Provisional rule: a newcomer is not put into the filter. It is compared with the landmark
//      candidates, tracked outside the filter: a candidate is a position (the inverse model at
//      the robot estimate of each sighting, fused by information weighting) with a covariance
//      from the measurement noise only, P = G_z R G_z^T (over a few frames the robot's error is
//      common to all sightings). A newcomer within chi2(2, gate_probability) of a candidate (and
//      within candidate_max_distance, if set) is one more sighting of it; otherwise it starts a
//      new candidate. A candidate with `confirmations` sightings within `provisional_window`
//      frames becomes a landmark: its LATEST sighting gets a fresh id (0, 1, 2, ..., never
//      reused), so the filter initialises the landmark from that observation. The earlier
//      sightings are never given to the filter. A candidate that is not confirmed within the
//      window is dropped and counted as clutter.
//
// associate() keeps the frame's size and order: it sets landmark_id to the landmark's id for
// matched and newly confirmed observations and to -1 for every dropped one (ambiguous,
// provisional); any id the frame carried before is overwritten. New landmarks need an
// invertible measurement model (range-bearing, Cartesian); associate() throws
// std::invalid_argument for any other. The per-frame path reuses member buffers.

#include <Eigen/Core>
#include <cstdint>
#include <utility>
#include <vector>

#include "ocslam/core/measurement_model.h"
#include "ocslam/core/pose2.h"
#include "ocslam/core/recording.h"
#include "ocslam/core/types.h"
#include "ocslam/estimators/slam_state.h"

namespace ocslam::association {

enum class AssociationMethod { kNearestNeighbour, kJointCompatibility };

struct AssociatorOptions {
  AssociationMethod method = AssociationMethod::kJointCompatibility;
  /// Pairing gate: chi-square quantile (m degrees of freedom; m * pairings for JCBB).
  double gate_probability = 0.99;
  /// An unpaired observation starts or extends a candidate only when its d2 to every mapped
  /// landmark exceeds this chi-square quantile (m dof); in between it is dropped as ambiguous.
  double new_landmark_probability = 0.9999;
  /// JCBB only for frames with at most this many individually compatible observations.
  int jcbb_max_observations = 20;
  /// JCBB search budget (hypothesis extensions tried) per frame; beyond it, nearest neighbour.
  std::int64_t jcbb_max_nodes = 100000;
  /// Sightings (the first included) that make a candidate a landmark ...
  int confirmations = 3;
  /// ... within this many consecutive frames from its first sighting.
  int provisional_window = 5;
  /// Optional extra test for candidate sightings: Euclidean distance in m (<= 0: not used).
  double candidate_max_distance = 0.0;
};

struct AssociatorCounters {
  std::int64_t frames = 0;               ///< associate() calls
  std::int64_t observations = 0;         ///< observations seen by associate()
  std::int64_t matched = 0;              ///< paired with a mapped landmark
  std::int64_t new_landmarks = 0;        ///< candidates confirmed, each a new id for the filter
  std::int64_t candidates_started = 0;   ///< newcomers that started a candidate
  std::int64_t candidate_sightings = 0;  ///< newcomers that extended a candidate, not confirming
  std::int64_t clutter_dropped = 0;      ///< candidates that expired unconfirmed
  std::int64_t ambiguous_dropped = 0;    ///< observations dropped as ambiguous
  std::int64_t jcbb_frames = 0;          ///< frames paired by JCBB
  std::int64_t nn_fallback_frames = 0;   ///< JCBB frames that fell back to nearest neighbour
};

/// What associate() decided for one observation.
enum class Decision : std::uint8_t {
  kMatched,      ///< paired with a mapped landmark
  kNewLandmark,  ///< confirmed a candidate: a new id, the filter initialises it
  kProvisional,  ///< started or extended a candidate: not given to the filter
  kAmbiguous     ///< dropped
};

/// A prediction of the robot to associate against instead of the state's robot block: the
/// predicted pose and covariance and the robot Jacobian Phi that maps the robot-landmark
/// cross-covariances (P_RL <- Phi P_RL), as an EKF propagation would.
struct RobotPrediction {
  core::Pose2 x = core::Pose2::Zero();
  Eigen::Matrix3d P_RR = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d Phi = Eigen::Matrix3d::Identity();
};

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
  /// candidates, no counters) against the state with its robot replaced by `robot`: a guess of
  /// the next pose's landmarks before propagating (the OC-EKF's propagation needs them).
  void predictIds(const estimators::SlamState& state, const core::MeasurementModel& model,
                  const RobotPrediction& robot, const std::vector<core::Observation>& frame,
                  std::vector<int>* ids);

  const AssociatorOptions& options() const { return options_; }
  const AssociatorCounters& counters() const { return counters_; }
  /// One decision per observation of the last associate() call.
  const std::vector<Decision>& decisions() const { return decisions_; }
  /// Candidates currently tracked.
  int candidateCount() const { return static_cast<int>(candidates_.size()); }
  /// The id the next confirmed landmark gets (= landmarks created so far).
  int nextId() const { return next_id_; }

 private:
  struct LandmarkLinearization {
    MeasVec z_hat;
    MeasJacRobot H_R;
    MeasJacLandmark H_L;
    Eigen::Matrix<double, 3, 2> P_RL;  ///< robot-landmark cross-covariance (after Phi)
    MeasCov S;                         ///< H P H^T, without R
  };
  struct Candidate {
    Eigen::Vector2d p = Eigen::Vector2d::Zero();
    Eigen::Matrix2d P = Eigen::Matrix2d::Identity();
    int sightings = 0;
    std::int64_t first_frame = 0;
    bool seen_this_frame = false;
  };
  struct Pairing {
    double d2;
    int obs;
    int target;
    bool operator<(const Pairing& o) const {
      if (d2 != o.d2) return d2 < o.d2;
      return obs != o.obs ? obs < o.obs : target < o.target;
    }
  };

  void linearizeLandmarks(const estimators::SlamState& state, const core::MeasurementModel& model,
                          const RobotPrediction& robot);
  /// min_d2_ and the individually compatible pairings (sorted).
  void computeDistances(const core::MeasurementModel& model,
                        const std::vector<core::Observation>& frame);
  void pairNearestNeighbour(int landmarks);
  /// Returns false (leaving pairing_ untouched) when the frame is too large or the budget ran out.
  bool pairJointCompatibility(const estimators::SlamState& state,
                              const core::MeasurementModel& model,
                              const std::vector<core::Observation>& frame);
  void searchJcbb(int level, int pairs, double d2);
  /// Extends the joint factorisation by (obs, slot) at block `pairs`; false if not positive.
  bool extendJoint(int pairs, int obs, int slot, double d2, double* d2_new);
  MeasCov crossCovariance(int slot_a, int slot_b) const;
  /// Step 4 of the file comment for the frame's newcomers_ (robot estimate x_R).
  void handleNewcomers(const core::Pose2& x_R, const core::MeasurementModel& model,
                       std::vector<core::Observation>& frame);
  /// Drops the candidates whose provisional window has passed (clutter); clears seen_this_frame.
  void expireCandidates();
  /// newcomer_p_, newcomer_P_: each newcomer's position and measurement-noise covariance.
  void placeNewcomers(const core::Pose2& x_R, const core::MeasurementModel& model,
                      const std::vector<core::Observation>& frame);
  /// Whether newcomer n may be a sighting of candidate c: within candidate_max_distance (if set)
  /// and d2 (then set) within chi2(2, gate_probability).
  bool newcomerFits(int n, const Candidate& c, double* d2) const;
  /// candidate_pairs_: the fitting (newcomer, existing candidate) pairs, by increasing d2.
  void pairNewcomersWithCandidates();
  /// Fuses newcomers into candidates along candidate_pairs_, each newcomer and each candidate at
  /// most once (newcomer_state_); confirms the candidates with enough sightings (marked by
  /// sightings = -1) and returns whether there were any.
  bool extendCandidates(std::vector<core::Observation>& frame);
  /// The newcomers not fused start candidates (after the first `existing` ones), unless another
  /// newcomer of the frame took their candidate: then they are ambiguous.
  void startCandidates(int existing, std::vector<core::Observation>& frame);
  void confirm(core::Observation& obs, int index);
  double threshold(int dof) const;

  AssociatorOptions options_;
  AssociatorCounters counters_;
  int next_id_ = 0;
  std::int64_t frame_index_ = 0;
  std::vector<Candidate> candidates_;
  std::vector<Decision> decisions_;
  std::vector<double> gate_by_dof_;  ///< chi2(dof, gate_probability), dof = 0 .. max
  double new_threshold_[kMaxMeasurementDim + 1] = {};

  // Per-frame workspace (reused).
  RobotPrediction robot_;
  int m_ = 0;
  std::vector<LandmarkLinearization> lin_;
  std::vector<double> min_d2_;
  std::vector<Pairing> compatible_;  ///< individually compatible (obs, slot), by increasing d2
  std::vector<int> pairing_;         ///< per observation: the paired slot or -1
  std::vector<char> slot_taken_;
  std::vector<int> newcomers_;
  std::vector<char> newcomer_state_;
  std::vector<Eigen::Vector2d> newcomer_p_;
  std::vector<Eigen::Matrix2d> newcomer_P_;
  std::vector<Pairing> candidate_pairs_;

  // JCBB workspace.
  const estimators::SlamState* jc_state_ = nullptr;
  const core::MeasurementModel* jc_model_ = nullptr;
  const std::vector<core::Observation>* jc_frame_ = nullptr;
  std::vector<int> jc_order_;                  ///< observations with compatible landmarks
  std::vector<int> jc_cursor_;                 ///< per observation: bucket bounds, then fill cursor
  std::vector<int> jc_compat_begin_;           ///< per jc_order_ entry, into jc_compat_ (+ end)
  std::vector<int> jc_compat_;                 ///< compatible slots, by increasing d2
  std::vector<std::pair<int, int>> jc_stack_;  ///< (obs, slot) of the current hypothesis
  std::vector<int> jc_hypothesis_, jc_best_;   ///< per jc_order_ entry: slot or -1
  int jc_best_pairs_ = 0;
  double jc_best_d2_ = 0.0;
  std::int64_t jc_nodes_ = 0;
  bool jc_exhausted_ = false;
  Eigen::MatrixXd jc_L_;  ///< lower Cholesky factor of the joint innovation covariance
  Eigen::VectorXd jc_y_;  ///< L^-1 nu of the joint innovation
  Eigen::MatrixXd jc_W_;  ///< workspace: L^-1 B
};

}  // namespace ocslam::association
