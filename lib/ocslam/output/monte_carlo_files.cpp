#include "ocslam/output/monte_carlo_files.h"

#include <cstdio>

#include "ocslam/io/atomic_file.h"
#include "ocslam/output/json_keys.h"
#include "ocslam/output/replay_files.h"
#include "ocslam/output/version.h"
#include "ocslam/replay/monte_carlo_report.h"

namespace ocslam::output {

using replay::MonteCarloResult;

nlohmann::json monteCarloJson(const nlohmann::json& study, const MonteCarloResult& result,
                              int threads) {
  nlohmann::json j;
  j[keys::kVersion] = version();
  j[keys::kScenario] = study.value(keys::kScenario, nlohmann::json(nullptr));
  j[keys::kRuns] = result.runs;
  j[keys::kSeed] = study.value(keys::kSeed, nlohmann::json(nullptr));
  j[keys::kMapSeed] = study.value(keys::kMapSeed, nlohmann::json(nullptr));
  j[keys::kReference] = "truth";
  j[keys::kPoses] = result.step_times.size();
  // wall time and thread count vary between runs of the same study; everything else is a
  // function of the inputs and seed.
  j[keys::kWallTime] = result.wall_time_s;
  j[keys::kThreads] = threads;
  j[keys::kFilters] = nlohmann::json::array();
  for (const auto& r : replay::monteCarloRows(result)) {
    nlohmann::json f = estimatorJson(r);
    f.erase(keys::kFinalPose);
    f.erase(keys::kLandmarksMapped);
    f[keys::kCpuTimePerRun] = result.runs > 0 ? r.cpu_time_s / result.runs : 0.0;
    f[keys::kFailedRuns] = r.failed_runs;
    f.erase(keys::kFailure);
    j[keys::kFilters].push_back(f);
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

}  // namespace ocslam::output
