#include "ocslam/replay/evaluation.h"

#include <algorithm>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>

#include "ocslam/association/data_associator.h"
#include "ocslam/estimators/state_health.h"
#include "ocslam/eval/run_statistics.h"
#include "ocslam/registry/estimator_registry.h"

namespace ocslam::replay {
namespace {

/// What eval::ReferenceScorer::score reads of the state at each step (the robot pose and
/// covariance, and the mean and covariance of each of the reference's landmarks the state has
/// mapped), kept during an aligned run to be scored after it, once the whole trajectory has
/// given the alignment. Copies, so the scores are those of the live state to the last bit.
class KeptSteps {
 public:
  explicit KeptSteps(const eval::Reference& reference) : reference_poses_(reference.poses.size()) {
    // The landmarks the scorer scores: the chosen ones, else all, each only with a position.
    std::vector<int> ids = reference.scored_landmarks;
    if (ids.empty())
      for (const auto& [id, p] : reference.landmarks) ids.push_back(id);
    for (int id : ids)
      if (reference.landmarks.count(id)) ids_.push_back(id);
  }

  /// Keeps step `step` (the steps come in order from 0); throws as the scorer would for a step
  /// the reference does not have.
  void keep(int step, const estimators::SlamState& s) {
    if (step < 0 || static_cast<std::size_t>(step) >= reference_poses_)
      throw std::out_of_range("no reference pose for this step");
    Step k;
    k.x = s.robot();
    k.P = s.robotCov();
    k.first = landmarks_.size();
    for (int id : ids_) {
      const int slot = s.slotOf(id);
      if (slot >= 0) landmarks_.push_back({id, s.landmark(slot), s.landmarkCov(slot)});
    }
    k.count = landmarks_.size() - k.first;
    steps_.push_back(k);
  }

  /// Scores every kept step, in order, with `scorer`.
  void scoreAll(eval::ReferenceScorer& scorer) const {
    for (std::size_t k = 0; k < steps_.size(); ++k) scorer.score(static_cast<int>(k), stateAt(k));
  }

 private:
  struct Step {
    core::Pose2 x;
    Eigen::Matrix3d P;
    std::size_t first = 0, count = 0;  ///< its landmarks in landmarks_
  };
  struct Landmark {
    int id;
    Eigen::Vector2d p;
    Eigen::Matrix2d P;
  };

  /// A state holding exactly the kept values of step k (written in place: no wrapping of the
  /// heading, no symmetrisation), the blocks the scorer does not read zero.
  estimators::SlamState stateAt(std::size_t k) const {
    const Step& step = steps_[k];
    estimators::SlamState s(core::Pose2::Zero(), Eigen::Matrix3d::Zero(),
                            static_cast<int>(step.count));
    for (std::size_t i = 0; i < step.count; ++i)
      s.addLandmark(landmarks_[step.first + i].id, Eigen::Vector2d::Zero(),
                    Eigen::MatrixXd::Zero(2, s.dim()), Eigen::Matrix2d::Zero());
    s.mean().head<3>() = step.x;
    s.cov().topLeftCorner<3, 3>() = step.P;
    for (std::size_t i = 0; i < step.count; ++i) {
      const Landmark& l = landmarks_[step.first + i];
      const int index = estimators::SlamState::index(s.slotOf(l.id));
      s.mean().segment<2>(index) = l.p;
      s.cov().block<2, 2>(index, index) = l.P;
    }
    return s;
  }

  std::size_t reference_poses_;
  std::vector<int> ids_;
  std::vector<Step> steps_;
  std::vector<Landmark> landmarks_;
};

}  // namespace

EstimatorRun runAndScore(const core::Recording& recording, const std::string& name,
                         const EvaluationOptions& options) {
  eval::Reference truth;
  const eval::Reference* reference = options.reference;
  if (!reference && recording.hasTruth()) {
    truth = eval::truthReference(recording);
    reference = &truth;
  }
  // An aligned run keeps its steps and scores them at the end; any other scores as it goes.
  const bool aligned = options.align != eval::AlignmentMode::kNone && reference;
  EstimatorRun run;
  const int health_interval =
      options.health_interval < 0 ? options.estimator.health_interval : options.health_interval;
  auto est = registry::makeEstimator(name, options.estimator);
  const bool scored = reference != nullptr;
  std::optional<eval::ReferenceScorer> scorer;
  std::optional<KeptSteps> kept;
  if (aligned)
    kept.emplace(*reference);
  else if (scored)
    scorer.emplace(*reference);
  const int last = static_cast<int>(recording.steps.size()) - 1;
  ReplayOptions replay_options;
  std::optional<association::DataAssociator> associator;
  if (needsAssociation(recording)) {
    associator.emplace(options.association);
    replay_options.associator = &*associator;
  }
  int steps_done = 0;
  replay_options.on_step = [&](int k, const estimators::SlamState& s) {
    steps_done = k + 1;
    if (run.failure_step >= 0) return;  // failed earlier: nothing more is scored
    const bool full = health_interval > 0 && (k % health_interval == 0 || k == last);
    if (auto problem = estimators::checkStateHealth(s, full)) {
      run.failure_step = k;
      run.failure_reason = *problem;
      return;
    }
    if (scorer) scorer->score(k, s);
    if (kept) kept->keep(k, s);
  };
  try {
    run.result = replay(recording, *est, replay_options);
  } catch (const std::exception& e) {
    // An estimator that throws on data the loaders accepted fails this run like a health-check
    // failure: its result is flagged, the other estimators' results are kept
    // (docs/reliability.md).
    if (run.failure_step < 0) {
      run.failure_step = steps_done;
      run.failure_reason = std::string("the estimator stopped with an error: ") + e.what();
    }
  }
  eval::EstimatorReport& r = run.report;
  // The reference the steps are scored against: moved into the estimate's frame when aligned.
  std::optional<eval::Reference> moved;
  if (aligned) {
    std::vector<core::Pose2> trajectory;
    for (const auto& s : run.result.trajectory) trajectory.push_back(s.x);
    const std::optional<core::Se2d> T_ref_est =
        eval::fitAlignment(options.align, trajectory, *reference);
    // Reference coordinates into the estimate's frame: T_est_ref = T_ref_est^-1.
    moved = T_ref_est ? eval::transformed(*reference, T_ref_est->inverse()) : *reference;
    scorer.emplace(*moved);
    kept->scoreAll(*scorer);
    r.alignment.mode = options.align;
    if (T_ref_est) r.alignment.T_ref_est = *T_ref_est;
  }
  const eval::Reference* scored_against = moved ? &*moved : reference;
  if (scorer) run.errors = scorer->errors();

  r.name = name;
  eval::RunOutcome& outcome = r.run.emplace();
  outcome.failure_step = run.failure_step;
  outcome.failure_reason = run.failure_reason;
  if (!run.result.trajectory.empty()) outcome.final_pose = run.result.trajectory.back().x;
  outcome.landmarks_mapped = static_cast<int>(run.result.final_map.size());
  eval::Accuracy& accuracy = r.accuracy;
  accuracy.scored = scored && run.failure_step < 0;
  if (accuracy.scored) {
    accuracy.errors = eval::summarizeRun(run.errors);
    accuracy.errors.has_heading = scored_against->has_heading;
    if (accuracy.errors.has_heading)
      accuracy.pose_nees_in_band_fraction = eval::shareInsideChiSquareBand(run.errors.pose_nees, 3);
  }
  eval::WorkReport& work = r.work;
  work.cpu_time_s = run.result.cpu_time_s;
  work.outliers_rejected = run.result.counters.outliers_rejected;
  work.cholesky_jitters = run.result.counters.cholesky_jitters;
  work.counters = est->workCounters();
  if (const std::optional<estimators::CpuSplit> split = est->cpuSplit()) {
    // The split of the estimator's CPU time (docs/performance.md): the association's, and what
    // is left after it and the estimator's own timed parts, i.e. its incremental updates.
    eval::CpuBreakdown& cpu = work.cpu_split.emplace();
    cpu.estimator = *split;
    cpu.association_s = run.result.association_cpu_time_s;
    double timed = cpu.association_s;
    timed += split->batch_s;
    timed += split->covariance_s;
    cpu.incremental_s = run.result.cpu_time_s - timed;
  }
  if (run.result.associated) {
    eval::AssociationReport& a = r.association.emplace();
    a.matched = run.result.association.matched;
    a.ambiguous_dropped = run.result.association.ambiguous_dropped;
    a.clutter_dropped = run.result.association.clutter_dropped;
  }
  return run;
}

bool needsAssociation(const core::Recording& recording) {
  for (const core::Step& s : recording.steps)
    for (const core::Observation& o : s.observations)
      if (o.landmark_id < 0) return true;
  return false;
}

}  // namespace ocslam::replay
