#include "ocslam/replay/monte_carlo_report.h"

#include <cstdio>

#include "ocslam/io/atomic_file.h"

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

nlohmann::json monteCarloJson(const nlohmann::json& study, const MonteCarloResult& result,
                              int threads) {
  nlohmann::json j;
  j["scenario"] = study.value("scenario", nlohmann::json(nullptr));
  j["runs"] = result.runs;
  j["seed"] = study.value("seed", nlohmann::json(nullptr));
  j["map_seed"] = study.value("map_seed", nlohmann::json(nullptr));
  j["reference"] = "truth";
  j["poses"] = result.step_times.size();
  // wall time and thread count vary between runs of the same study; everything else is a
  // function of the inputs and seed.
  j["wall_time_s"] = result.wall_time_s;
  j["threads"] = threads;
  j["filters"] = nlohmann::json::array();
  for (const auto& r : monteCarloRows(result)) {
    nlohmann::json f = eval::toJson(r);
    f.erase("final_pose");
    f.erase("landmarks_mapped");
    f["cpu_time_per_run_s"] = result.runs > 0 ? r.cpu_time_s / result.runs : 0.0;
    f["failed_runs"] = r.failed_runs;
    f.erase("failure");
    j["filters"].push_back(f);
  }
  return j;
}

void writeMonteCarloCurves(const std::string& dir, const MonteCarloResult& result) {
  for (const auto& e : result.estimators) {
    io::AtomicFile f(dir + "/" + e.name + "_curves.csv");
    const auto pr = e.accumulator.positionRmse(), hr = e.accumulator.headingRmse(),
               ne = e.accumulator.poseNees(), lr = e.accumulator.landmarkRmse(),
               ln = e.accumulator.landmarkNees();
    f.stream()
        << "step,t,position_rmse_m,heading_rmse_rad,pose_nees,landmark_rmse_m,landmark_nees\n";
    char buf[256];
    for (std::size_t k = 0; k < pr.size(); ++k) {
      std::snprintf(buf, sizeof buf, "%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", k,
                    k < result.step_times.size() ? result.step_times[k] : 0.0, pr[k], hr[k], ne[k],
                    lr[k], ln[k]);
      f.stream() << buf;
    }
    f.commit();
  }
}

}  // namespace ocslam::replay
