#include "ocslam/replay/monte_carlo_report.h"

#include <cstdio>

namespace ocslam::replay {

std::vector<eval::EstimatorReport> monteCarloRows(const MonteCarloResult& result) {
  std::vector<eval::EstimatorReport> rows;
  for (const auto& e : result.estimators) {
    eval::EstimatorReport r;
    r.name = e.name;
    r.errors = e.accumulator.summary();
    r.cpu_time_s = e.cpu_time_s;
    r.outliers_rejected = e.outliers_rejected;
    r.cholesky_jitters = e.cholesky_jitters;
    r.failed_runs = e.failed_runs;
    r.scored = e.accumulator.runs() > 0;
    rows.push_back(r);
  }
  return rows;
}

std::string monteCarloHeading(const std::string& title, int runs, std::uint64_t seed,
                              double wall_time_s) {
  char head[512];
  std::snprintf(head, sizeof head, "%s: %d Monte-Carlo runs, seed %llu (wall %.2f s)",
                title.c_str(), runs, static_cast<unsigned long long>(seed), wall_time_s);
  return head;
}

}  // namespace ocslam::replay
