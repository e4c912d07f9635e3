#pragma once
// Estimator: the interface the replay engine drives, and LandmarkFilter, the one filter loop
// every constant-size estimator (the EKF variants, the Std-/OC-UKF) shares. A variant only says
// how it linearises (its Jacobians or regression matrices); the covariance propagation (33),
// the Kalman update (21)-(24) and the augmentation (51) are written once, here.

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ocslam/core/recording.h"
#include "ocslam/estimators/delayed_initializer.h"
#include "ocslam/estimators/frame_prediction.h"
#include "ocslam/estimators/slam_state.h"

namespace ocslam::estimators {

struct EstimatorOptions {
  /// Mahalanobis gate on the innovation: reject a measurement whose squared Mahalanobis
  /// distance exceeds the chi-square quantile of `gate_probability` (m degrees of freedom).
  bool gate = false;
  double gate_probability = 0.997;
  /// Keep every Jacobian the filter used (for the observability matrix (54)); off by default.
  bool log_jacobians = false;
  /// Landmark capacity to reserve up front (the state grows geometrically beyond it).
  int reserve_landmarks = 0;
  /// State health checks of a replay (estimators::checkStateHealth): the cheap ones (finite,
  /// symmetric, non-negative diagonal, PSD robot block) after every step, the full PSD test of
  /// the whole covariance every health_interval steps and at the last step; 0: cheap ones only.
  int health_interval = 100;
  /// Delayed initialisation of models that need several measurements (bearing-only).
  DelayedInitOptions delayed_init;
};

/// What happened to one observation (kDeferred: buffered by the delayed initialisation).
enum class ObservationOutcome { kInitialized, kUpdated, kRejected, kSkipped, kDeferred };

/// One linearisation the filter used: a propagation (Phi_R) or a measurement (H_R, H_L on the
/// landmark in `slot`). `initialization` marks the measurement that created the landmark.
struct JacobianRecord {
  bool propagation = false;
  int step = 0;
  Eigen::Matrix3d Phi_R = Eigen::Matrix3d::Identity();
  int slot = -1;
  bool initialization = false;
  MeasJacRobot H_R;
  MeasJacLandmark H_L;
};

/// Counters every estimator keeps.
struct EstimatorCounters {
  std::int64_t propagations = 0;
  std::int64_t updates = 0;
  std::int64_t initializations = 0;
  std::int64_t outliers_rejected = 0;
  std::int64_t cholesky_jitters = 0;  ///< sigma-point factorisations that needed jitter
  std::int64_t deferred = 0;          ///< bearings buffered for a delayed initialisation
};

/// The parts of its CPU time an estimator times itself, in thread CPU seconds
/// (core::threadCpuSeconds), for the split the replay reports (docs/performance.md): the
/// incremental smoother's batch steps and covariance recoveries. What is left of the
/// estimator's time after these (and the association's) is its incremental work.
struct CpuSplit {
  double batch_s = 0.0;       ///< batch steps: relinearise, reorder, refactorise, iterate
  double covariance_s = 0.0;  ///< covariance recoveries after the batch steps
};

class Estimator {
 public:
  explicit Estimator(EstimatorOptions options) : options_(options) {}
  virtual ~Estimator() = default;

  /// The estimator's name in reports ("std-ekf", "oc-ukf", ...).
  virtual std::string name() const = 0;
  /// True if the estimator needs TRUTH lines (Ideal-EKF).
  virtual bool needsTruth() const { return false; }

  /// Starts over from the recording's START prior (and its models and truth).
  virtual void reset(const core::Recording& recording);
  /// True if the propagation reads the ids of the landmarks observed at the pose it propagates
  /// to (the OC-EKF's constrained linearisation point, docs/estimators.md). A driver of such an
  /// estimator hands them over by setUpcomingLandmarkIds() before each propagate(); for the
  /// others it need not compute them.
  virtual bool readsUpcomingLandmarkIds() const { return false; }
  /// The landmark ids observed at pose k+1, for the next propagate() (from k to k+1) only: the
  /// propagation consumes them, and one that was not preceded by a call sees no ids. A no-op
  /// unless readsUpcomingLandmarkIds().
  virtual void setUpcomingLandmarkIds(const std::vector<int>& /*ids*/) {}
  /// The state at the next pose as the association of its frame reads it, predicted before
  /// propagate(o, Q, dt) (docs/association.md, "In the replay engine"): what the next ids are
  /// guessed against. The default is one EKF propagation of the current robot block, Phi_R and
  /// G_R at the current estimate ((32)-(33), estimators/covariance_propagation.h), with the
  /// landmarks as they are. Changes nothing.
  virtual FramePrediction predictNextFrame(const ControlVec& o, const ControlCov& Q,
                                           double dt) const;
  /// Propagates from pose k to k+1 with control o (covariance Q) held for dt.
  virtual void propagate(const ControlVec& o, const ControlCov& Q, double dt) = 0;
  /// Initialises (first sight) or updates with one observation at the current pose.
  virtual ObservationOutcome observe(const core::Observation& obs) = 0;

  const SlamState& state() const { return state_; }
  /// Index of the current pose (0 at START, +1 per propagation).
  int step() const { return step_; }
  const EstimatorCounters& counters() const { return counters_; }
  /// Work counters particular to one estimator, as (name, value) pairs in a fixed order (the
  /// incremental smoother's batch steps, CPU split, ...): the replay copies them into its JSON
  /// (`counters`) and prints them with -v. Empty for the filters.
  virtual std::vector<std::pair<std::string, double>> workCounters() const { return {}; }
  /// The parts of its CPU time the estimator timed itself, for an estimator that times any
  /// (the incremental smoother); std::nullopt for the filters.
  virtual std::optional<CpuSplit> cpuSplit() const { return std::nullopt; }
  const std::vector<JacobianRecord>& jacobianLog() const { return jacobian_log_; }
  const EstimatorOptions& options() const { return options_; }

 protected:
  /// Kalman update (21)-(24) given P H^T (n x m, m = 1 or 2), S and the innovation nu:
  /// K = P H^T S^-1, x += K nu, P -= K S K^T = W W^T with W = P H^T L^-T (S = L L^T), both
  /// triangles in one pass, exactly symmetric. O(n m) plus the one O(n^2) pass, no allocation.
  /// Returns false if S is not positive definite.
  bool kalmanUpdate(const Eigen::Ref<const Eigen::MatrixXd>& PHt, const MeasCov& S,
                    const MeasVec& nu);
  /// Squared Mahalanobis distance nu^T S^-1 nu and the gate decision (counts rejections).
  bool passesGate(const MeasCov& S, const MeasVec& nu);
  /// The model of initialising observations: the recording's model if one measurement
  /// determines a landmark, else range-bearing (the delayed initialiser's synthetic z').
  const core::MeasurementModel& initializationModel() const { return *init_model_; }
  /// The observation that initialises the (unmapped) landmark of `obs`: `obs` itself for an
  /// invertible model; otherwise the delayed initialiser's synthetic range-bearing
  /// observation once it accepts the landmark, or nullptr while it waits (counted as deferred).
  const core::Observation* initializingObservation(const core::Observation& obs);
  /// Advances the delayed initialiser's dead reckoning; every propagate() calls it.
  void advanceDelayedInitialization(const ControlVec& o, const ControlCov& Q, double dt);
  /// Appends `record` to the Jacobian log; callers form it only if options().log_jacobians.
  void logJacobian(const JacobianRecord& record) { jacobian_log_.push_back(record); }
  /// The recording's true poses (nullptr without TRUTH lines) and landmarks, as of reset().
  const std::vector<core::Pose2>* truthPoses() const { return truth_poses_; }
  const std::map<int, Eigen::Vector2d>* truthLandmarks() const { return truth_landmarks_; }
  /// The landmark capacity reset() reserved (EstimatorOptions::reserve_landmarks, or the
  /// recording's distinct ids), at least 8: what workspaces are first sized for.
  int reservedLandmarks() const { return reserved_landmarks_; }

  // What every estimator drives its own way (IsamLike, in batch/, among them): the state, the
  // recording's models, the pose index and the counters. The rest is private to Estimator.
  SlamState state_;
  core::MotionModelPtr motion_;
  core::MeasurementModelPtr measurement_;
  int step_ = 0;
  EstimatorCounters counters_;

 private:
  EstimatorOptions options_;
  core::MeasurementModelPtr init_model_;
  DelayedInitializer delayed_;
  core::Observation synthetic_;  ///< the delayed initialiser's last synthetic observation
  const std::vector<core::Pose2>* truth_poses_ = nullptr;
  const std::map<int, Eigen::Vector2d>* truth_landmarks_ = nullptr;
  int reserved_landmarks_ = 8;
  std::vector<JacobianRecord> jacobian_log_;
  Eigen::MatrixXd W_buffer_;  ///< kalmanUpdate's reused n x m workspace: P H^T L^-T
};

/// Linearisation of one propagation: the new robot mean and covariance and the robot Jacobian
/// (analytic or inferred) that carries the robot-landmark cross-covariance (32)-(33).
struct PropagationLinearization {
  core::Pose2 x_R = core::Pose2::Zero();
  Eigen::Matrix3d Phi_R = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d P_RR = Eigen::Matrix3d::Zero();
};

/// Linearisation of one update: predicted measurement, H on (x_R, p_Lj), innovation covariance.
struct UpdateLinearization {
  MeasVec z_hat;
  MeasJacRobot H_R;
  MeasJacLandmark H_L;
  MeasCov S;
};

/// Linearisation of one initialisation: landmark mean, dp_L/dx_R, P_LL and the inferred or
/// analytic measurement Jacobians of the initialising measurement ((53) for the UKF).
struct InitializationLinearization {
  Eigen::Vector2d p_L = Eigen::Vector2d::Zero();
  Eigen::Matrix<double, 2, 3> A_x = Eigen::Matrix<double, 2, 3>::Zero();
  Eigen::Matrix2d P_LL = Eigen::Matrix2d::Zero();
  MeasJacRobot H_R;
  MeasJacLandmark H_L;
};

/// The shared filter loop of all constant-size (EKF-cost) estimators.
class LandmarkFilter : public Estimator {
 public:
  using Estimator::Estimator;
  void reset(const core::Recording& recording) override;
  void propagate(const ControlVec& o, const ControlCov& Q, double dt) final;
  ObservationOutcome observe(const core::Observation& obs) final;

 protected:
  virtual PropagationLinearization linearizePropagation(const ControlVec& o, const ControlCov& Q,
                                                        double dt) = 0;
  virtual UpdateLinearization linearizeUpdate(int slot, const core::Observation& obs) = 0;
  virtual InitializationLinearization linearizeInitialization(const core::Observation& obs) = 0;
  /// Hooks after the shared step (nullspace bookkeeping of the OC variants).
  virtual void afterPropagation(const PropagationLinearization&) {}
  virtual void afterInitialization(int /*slot*/, const InitializationLinearization&) {}

  /// For EKF-style linearisations. The innovation covariance (22) S = H P H^T + R of a
  /// measurement of landmark `slot` whose Jacobian is H_R on the robot and H_L on the landmark,
  /// from the robot and landmark blocks of P only (O(1), whatever n).
  MeasCov innovationCovariance(int slot, const MeasJacRobot& H_R, const MeasJacLandmark& H_L,
                               const MeasCov& R) const;
  /// Fills lin->A_x and lin->P_LL of a landmark initialised by inverting a measurement whose
  /// Jacobians are lin->H_R and lin->H_L (2 x 2, invertible): A_x = -H_L^-1 H_R and
  /// P_LL = H_L^-1 (H_R P_RR H_R^T + R) H_L^-T (docs/oc-ekf.md).
  void initializationFromJacobians(const MeasCov& R, InitializationLinearization* lin) const;

 private:
  Eigen::MatrixXd PHt_buffer_;  ///< the update's reused n x m workspace: P H^T (40)
};

}  // namespace ocslam::estimators
