#include "ocslam/replay/evaluation.h"

#include <algorithm>
#include <exception>
#include <optional>
#include <string>

#include "ocslam/estimators/state_health.h"
#include "ocslam/eval/run_statistics.h"
#include "ocslam/registry/estimator_registry.h"

namespace ocslam::replay {

EstimatorRun runAndScore(const core::Recording& recording, const std::string& name,
                         const estimators::EstimatorOptions& options,
                         const eval::Reference* reference, int health_interval,
                         const association::AssociatorOptions* association,
                         eval::AlignmentMode align) {
  eval::Reference truth;
  if (!reference && recording.hasTruth()) {
    truth = eval::truthReference(recording);
    reference = &truth;
  }
  if (align != eval::AlignmentMode::kNone && reference) {
    // First pass: the trajectory the alignment is fitted on; second: scored in its frame.
    const EstimatorRun first =
        runAndScore(recording, name, options, nullptr, health_interval, association);
    std::vector<core::Pose2> trajectory;
    for (const auto& s : first.result.trajectory) trajectory.push_back(s.x);
    const std::optional<eval::Se2Transform> T = eval::fitAlignment(align, trajectory, *reference);
    const eval::Reference moved = T ? eval::transformed(*reference, T->inverse()) : *reference;
    EstimatorRun run = runAndScore(recording, name, options, &moved, health_interval, association);
    run.report.alignment = eval::alignmentModeName(align);
    if (T) run.report.alignment_transform = *T;
    return run;
  }
  EstimatorRun run;
  if (health_interval < 0) health_interval = options.health_interval;
  auto est = registry::makeEstimator(name, options);
  const bool scored = reference != nullptr;
  std::optional<eval::ReferenceScorer> scorer;
  if (scored) scorer.emplace(*reference);
  const int last = static_cast<int>(recording.steps.size()) - 1;
  ReplayOptions replay_options;
  std::optional<association::DataAssociator> associator;
  if (needsAssociation(recording)) {
    associator.emplace(association ? *association : association::AssociatorOptions{});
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
  if (scorer) run.errors = scorer->errors();
  eval::EstimatorReport& r = run.report;
  r.name = name;
  r.failure_step = run.failure_step;
  r.failure_reason = run.failure_reason;
  r.scored = scored && run.failure_step < 0;
  if (r.scored) {
    r.errors = eval::summarizeRun(run.errors);
    r.errors.has_heading = reference->has_heading;
    if (r.errors.has_heading)
      r.pose_nees_in_band_fraction = eval::shareInsideChiSquareBand(run.errors.pose_nees, 3);
  }
  r.cpu_time_s = run.result.cpu_time_s;
  if (!run.result.trajectory.empty()) r.final_pose = run.result.trajectory.back().x;
  r.outliers_rejected = run.result.counters.outliers_rejected;
  r.cholesky_jitters = run.result.counters.cholesky_jitters;
  r.landmarks_mapped = static_cast<int>(run.result.final_map.size());
  r.associated = run.result.associated;
  r.associated_matched = run.result.association.matched;
  r.associated_ambiguous = run.result.association.ambiguous_dropped;
  r.associated_clutter = run.result.association.clutter_dropped;
  r.work_counters = est->workCounters();
  if (!r.work_counters.empty()) {
    // The split of the estimator's CPU time (docs/performance.md): the association's, and what
    // is left after the estimator's own timed parts (the smoother's batch steps and covariance
    // recoveries), i.e. its incremental updates.
    double timed = run.result.association_cpu_time_s;
    for (const auto& [key, value] : r.work_counters)
      if (key == "batch_cpu_s" || key == "covariance_cpu_s") timed += value;
    r.work_counters.emplace_back("association_cpu_s", run.result.association_cpu_time_s);
    r.work_counters.emplace_back("incremental_cpu_s", run.result.cpu_time_s - timed);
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
