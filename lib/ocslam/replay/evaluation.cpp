#include "ocslam/replay/evaluation.h"

#include <cstdio>

#include "ocslam/estimators/estimator_factory.h"
#include "ocslam/io/atomic_file.h"

namespace ocslam::replay {

EstimatorRun runAndScore(const core::Recording& recording, const std::string& name,
                         const estimators::EstimatorOptions& options) {
  EstimatorRun run;
  auto est = estimators::makeEstimator(name, options);
  const bool scored = recording.hasTruth();
  if (scored) {
    eval::TruthScorer scorer(recording.truth, recording.truth_landmarks);
    run.result = replay(recording, *est,
                        [&](int k, const estimators::SlamState& s) { scorer.score(k, s); });
    run.errors = scorer.errors();
  } else {
    run.result = replay(recording, *est);
  }
  eval::EstimatorReport& r = run.report;
  r.name = name;
  r.scored = scored;
  if (scored) r.errors = eval::summarizeRun(run.errors);
  r.cpu_time_s = run.result.cpu_time_s;
  if (!run.result.trajectory.empty()) r.final_pose = run.result.trajectory.back().x;
  r.outliers_rejected = run.result.counters.outliers_rejected;
  r.cholesky_jitters = run.result.counters.cholesky_jitters;
  r.landmarks_mapped = static_cast<int>(run.result.final_map.size());
  return run;
}

void writeTrajectoryCsv(const std::string& path, const EstimatorRun& run,
                        const core::Recording& recording) {
  io::AtomicFile f(path);
  std::ostream& out = f.stream();
  const bool scored = !run.errors.position_sq.empty();
  out << "step,t,x,y,phi,P_xx,P_xy,P_xphi,P_yy,P_yphi,P_phiphi";
  if (scored) out << ",true_x,true_y,true_phi,position_sq_error,heading_sq_error,pose_nees";
  out << "\n";
  char buf[512];
  for (std::size_t k = 0; k < run.result.trajectory.size(); ++k) {
    const StepEstimate& s = run.result.trajectory[k];
    std::snprintf(buf, sizeof buf, "%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g",
                  k, s.t, s.x(0), s.x(1), s.x(2), s.P(0, 0), s.P(0, 1), s.P(0, 2), s.P(1, 1),
                  s.P(1, 2), s.P(2, 2));
    out << buf;
    if (scored) {
      const core::Pose2& xt = recording.truth[k];
      std::snprintf(buf, sizeof buf, ",%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", xt(0), xt(1), xt(2),
                    run.errors.position_sq[k], run.errors.heading_sq[k], run.errors.pose_nees[k]);
      out << buf;
    }
    out << "\n";
  }
  f.commit();
}

}  // namespace ocslam::replay
