#include "ocslam/replay/monte_carlo_report.h"

#include <cstdio>

namespace ocslam::replay {

std::vector<eval::EstimatorReport> monteCarloRows(const MonteCarloResult& result) {
  std::vector<eval::EstimatorReport> rows;
  for (const auto& e : result.estimators) {
    eval::EstimatorReport r;
    r.name = e.name;
    r.accuracy.errors = e.accumulator.summary();
    r.accuracy.scored = e.accumulator.runs() > 0;
    r.work.cpu_time_s = e.cpu_time_s;
    r.work.outliers_rejected = e.outliers_rejected;
    r.work.cholesky_jitters = e.cholesky_jitters;
    eval::MonteCarloStatistics& m = r.monte_carlo.emplace();
    m.failed_runs = e.failed_runs;
    m.diverged_runs = e.diverged_runs;
    if (r.accuracy.scored) {
      m.median_pose_nees = runDistributions(e).robot_pose_nees.median;
      const StudyVerdict v = studyVerdict(e);
      m.anees_inside_fraction = v.pose.inside_fraction;
      m.consistent = v.pose.consistent;
    }
    rows.push_back(r);
  }
  return rows;
}

RunDistributions runDistributions(const MonteCarloEstimatorResult& e) {
  std::vector<double> pos, head, nees, lpos, lnees;
  for (const RunRecord& r : e.per_run) {
    if (r.failed) continue;
    pos.push_back(r.errors.robot_position_rmse_m);
    head.push_back(r.errors.robot_heading_rmse_rad);
    nees.push_back(r.errors.robot_pose_nees);
    lpos.push_back(r.errors.landmark_position_rmse_m);
    lnees.push_back(r.errors.landmark_position_nees);
  }
  return {eval::distributionOf(pos), eval::distributionOf(head), eval::distributionOf(nees),
          eval::distributionOf(lpos), eval::distributionOf(lnees)};
}

StudyVerdict studyVerdict(const MonteCarloEstimatorResult& e) {
  StudyVerdict v;
  const int runs = e.accumulator.runs();
  if (runs < 1) return v;
  v.pose = eval::aneesVerdict(e.accumulator.poseNees(), 3, runs);
  v.landmark = eval::aneesVerdict(e.accumulator.landmarkNees(), 2, runs);
  return v;
}

std::string monteCarloHeading(const std::string& title, int runs, std::uint64_t seed,
                              double wall_time_s) {
  char head[512];
  std::snprintf(head, sizeof head, "%s: %d Monte-Carlo runs, seed %llu (wall %.2f s)",
                title.c_str(), runs, static_cast<unsigned long long>(seed), wall_time_s);
  return head;
}

}  // namespace ocslam::replay
