#include "ocslam/replay/evaluation.h"

#include <algorithm>
#include <cstdio>
#include <optional>

#include "ocslam/registry/estimator_registry.h"
#include "ocslam/estimators/state_health.h"
#include "ocslam/io/atomic_file.h"
#include "ocslam/io/trajectory_writer.h"

namespace ocslam::replay {

EstimatorRun runAndScore(const core::Recording& recording, const std::string& name,
                         const estimators::EstimatorOptions& options,
                         const eval::Reference* reference, int health_interval,
                         const association::AssociatorOptions* association) {
  EstimatorRun run;
  if (health_interval < 0) health_interval = options.health_interval;
  auto est = registry::makeEstimator(name, options);
  eval::Reference truth;
  if (!reference && recording.hasTruth()) {
    truth = eval::truthReference(recording);
    reference = &truth;
  }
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
  replay_options.on_step = [&](int k, const estimators::SlamState& s) {
    if (run.failure_step >= 0) return;  // failed earlier: nothing more is scored
    const bool full = health_interval > 0 && (k % health_interval == 0 || k == last);
    if (auto problem = estimators::checkStateHealth(s, full)) {
      run.failure_step = k;
      run.failure_reason = *problem;
      return;
    }
    if (scorer) scorer->score(k, s);
  };
  run.result = replay(recording, *est, replay_options);
  if (scorer) run.errors = scorer->errors();
  eval::EstimatorReport& r = run.report;
  r.name = name;
  r.failure_step = run.failure_step;
  r.failure_reason = run.failure_reason;
  r.scored = scored && run.failure_step < 0;
  if (r.scored) {
    r.errors = eval::summarizeRun(run.errors);
    r.errors.has_heading = reference->has_heading;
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
  return run;
}

bool needsAssociation(const core::Recording& recording) {
  for (const core::Step& s : recording.steps)
    for (const core::Observation& o : s.observations)
      if (o.landmark_id < 0) return true;
  return false;
}

void writeTrajectoryCsv(const std::string& path, const EstimatorRun& run,
                        const eval::Reference* reference) {
  io::AtomicFile f(path);
  std::ostream& out = f.stream();
  const bool scored = reference && !run.errors.position_sq.empty();
  out << "step,t,x,y,phi,P_xx,P_xy,P_xphi,P_yy,P_yphi,P_phiphi";
  if (scored) out << ",ref_x,ref_y,ref_phi,position_sq_error,heading_sq_error,pose_nees";
  out << "\n";
  char buf[512];
  for (std::size_t k = 0; k < run.result.trajectory.size(); ++k) {
    const StepEstimate& s = run.result.trajectory[k];
    std::snprintf(buf, sizeof buf,
                  "%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", k, s.t, s.x(0),
                  s.x(1), s.x(2), s.P(0, 0), s.P(0, 1), s.P(0, 2), s.P(1, 1), s.P(1, 2), s.P(2, 2));
    out << buf;
    if (scored && reference->validAt(k)) {
      const core::Pose2& xt = reference->poses[k];
      std::snprintf(buf, sizeof buf, ",%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", xt(0), xt(1), xt(2),
                    run.errors.position_sq[k], run.errors.heading_sq[k], run.errors.pose_nees[k]);
      out << buf;
    } else if (scored) {
      out << ",,,,,,";
    }
    out << "\n";
  }
  f.commit();
}

void writeLandmarksCsv(const std::string& path, const EstimatorRun& run) {
  io::AtomicFile f(path);
  f.stream() << "id,x,y,P_xx,P_xy,P_yy\n";
  char buf[256];
  for (const auto& [id, m] : run.result.final_map) {
    std::snprintf(buf, sizeof buf, "%d,%.17g,%.17g,%.17g,%.17g,%.17g\n", id, m.p(0), m.p(1),
                  m.P(0, 0), m.P(0, 1), m.P(1, 1));
    f.stream() << buf;
  }
  f.commit();
}

void writeReferenceLandmarksCsv(const std::string& path, const eval::Reference& reference) {
  io::AtomicFile f(path);
  f.stream() << "id,x,y,scored\n";
  char buf[256];
  for (const auto& [id, p] : reference.landmarks) {
    const bool scored =
        reference.scored_landmarks.empty() ||
        std::find(reference.scored_landmarks.begin(), reference.scored_landmarks.end(), id) !=
            reference.scored_landmarks.end();
    std::snprintf(buf, sizeof buf, "%d,%.17g,%.17g,%d\n", id, p(0), p(1), scored ? 1 : 0);
    f.stream() << buf;
  }
  f.commit();
}

void writeTrajectoryTum(const std::string& dir, const EstimatorRun& run) {
  std::vector<io::TimedPose2> poses;
  poses.reserve(run.result.trajectory.size());
  for (const StepEstimate& s : run.result.trajectory) poses.push_back({s.t, s.x, s.P});
  io::writeTum(dir + "/" + run.report.name + ".tum", poses);
  io::writePose2d(dir + "/" + run.report.name + ".pose2d", poses);
}

bool writeReferenceTum(const std::string& dir, const core::Recording& recording,
                       const eval::Reference& reference) {
  if (!reference.has_heading) return false;
  std::vector<io::TimedPose2> poses;
  for (std::size_t k = 0; k < reference.poses.size() && k < recording.steps.size(); ++k)
    if (reference.validAt(k))
      poses.push_back({recording.steps[k].t, reference.poses[k], Eigen::Matrix3d::Zero()});
  io::writeTum(dir + "/reference.tum", poses);
  io::writePose2d(dir + "/reference.pose2d", poses);
  return true;
}

}  // namespace ocslam::replay
