#include "ocslam/output/monte_carlo_files.h"

#include <cstdio>

#include "ocslam/io/atomic_file.h"
#include "ocslam/output/json_keys.h"
#include "ocslam/output/replay_files.h"
#include "ocslam/output/version.h"
#include "ocslam/replay/monte_carlo_report.h"

namespace ocslam::output {

using replay::MonteCarloResult;

namespace {

nlohmann::json metrics(const eval::ErrorSummary& m) {
  return {{keys::kPositionRmse, m.robot_position_rmse_m},
          {keys::kHeadingRmse, m.robot_heading_rmse_rad},
          {keys::kPoseNees, m.robot_pose_nees},
          {keys::kLandmarkRmse, m.landmark_position_rmse_m},
          {keys::kLandmarkNees, m.landmark_position_nees},
          {keys::kPositionSigma, m.robot_position_sigma_m},
          {keys::kHeadingSigma, m.robot_heading_sigma_rad}};
}

nlohmann::json quantileMetrics(const replay::RunDistributions& d,
                               double eval::Distribution::*which) {
  return {{keys::kPositionRmse, d.robot_position_rmse_m.*which},
          {keys::kHeadingRmse, d.robot_heading_rmse_rad.*which},
          {keys::kPoseNees, d.robot_pose_nees.*which},
          {keys::kLandmarkRmse, d.landmark_position_rmse_m.*which},
          {keys::kLandmarkNees, d.landmark_position_nees.*which}};
}

}  // namespace

nlohmann::json runRecordJson(const replay::RunRecord& r) {
  nlohmann::json j = metrics(r.errors);
  j[keys::kRun] = r.run;
  j[keys::kSeed] = r.seed;
  j[keys::kFailed] = r.failed;
  j[keys::kDiverged] = r.diverged;
  j[keys::kCpuTime] = r.cpu_time_s ? nlohmann::json(*r.cpu_time_s) : nlohmann::json(nullptr);
  if (r.failed)
    for (const char* k :
         {keys::kPositionRmse, keys::kHeadingRmse, keys::kPoseNees, keys::kLandmarkRmse,
          keys::kLandmarkNees, keys::kPositionSigma, keys::kHeadingSigma})
      j[k] = nullptr;
  return j;
}

void addRunStatistics(const replay::MonteCarloEstimatorResult& e, nlohmann::json* f) {
  nlohmann::json& j = *f;
  j[keys::kPerRun] = nlohmann::json::array();
  for (const replay::RunRecord& r : e.per_run) j[keys::kPerRun].push_back(runRecordJson(r));
  j[keys::kDivergedRuns] = e.diverged_runs;
  const eval::DivergenceRule rule;  // the rule replay::runMonteCarlo applies
  char rule_text[256];
  std::snprintf(rule_text, sizeof rule_text,
                "pose NEES above the chi-square(%g) %g quantile (%.3f) at more than %g%% of the "
                "last max(%d, %g%% of the) scored steps",
                rule.dof, rule.probability, rule.threshold(), 100.0 * rule.share_above,
                rule.min_window, 100.0 * rule.window_fraction);
  j[keys::kDivergenceRule] = rule_text;
  const bool any = e.accumulator.runs() > 0;
  const replay::RunDistributions d = replay::runDistributions(e);
  j[keys::kMedian] = any ? quantileMetrics(d, &eval::Distribution::median) : nullptr;
  j[keys::kP05] = any ? quantileMetrics(d, &eval::Distribution::p05) : nullptr;
  j[keys::kP95] = any ? quantileMetrics(d, &eval::Distribution::p95) : nullptr;
  j[keys::kMax] = any ? quantileMetrics(d, &eval::Distribution::max) : nullptr;
  j[keys::kMeanWithoutDiverged] = e.accumulator_without_diverged.runs() > 0
                                      ? metrics(e.accumulator_without_diverged.summary())
                                      : nlohmann::json(nullptr);
  if (any) {
    const replay::StudyVerdict v = replay::studyVerdict(e);
    j[keys::kConsistency] = {
        {keys::kAneesInterval, {v.pose.interval.lo, v.pose.interval.hi}},
        {keys::kAneesInsideFraction, v.pose.inside_fraction},
        {keys::kConsistent, v.pose.consistent},
        {keys::kLandmarkAneesInterval, {v.landmark.interval.lo, v.landmark.interval.hi}},
        {keys::kLandmarkAneesInsideFraction, v.landmark.inside_fraction}};
  } else {
    j[keys::kConsistency] = nullptr;
  }
}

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
  const std::vector<eval::EstimatorReport> rows = replay::monteCarloRows(result);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const eval::EstimatorReport& r = rows[i];
    const replay::MonteCarloEstimatorResult& e = result.estimators[i];
    nlohmann::json f = estimatorJson(r);  // no single run's outcome: no final pose, failure
    f[keys::kCpuTimePerRun] = result.runs > 0 ? r.work.cpu_time_s / result.runs : 0.0;
    f[keys::kFailedRuns] = r.monte_carlo ? r.monte_carlo->failed_runs : 0;
    addRunStatistics(e, &f);
    j[keys::kFilters].push_back(f);
  }
  return j;
}

void writeMonteCarloCurves(const std::string& dir, const MonteCarloResult& result) {
  for (const auto& e : result.estimators) {
    // The per-run records (docs/outputs.md): what the box plots of --plot show.
    io::AtomicFile runs(dir + "/" + e.name + "_runs.csv");
    runs.stream() << "run,seed,failed,diverged,robot_position_rmse_m,robot_heading_rmse_rad,"
                     "robot_pose_nees,landmark_position_rmse_m,landmark_position_nees\n";
    for (const replay::RunRecord& r : e.per_run) {
      char line[320];
      if (r.failed)
        std::snprintf(line, sizeof line, "%d,%llu,1,0,,,,,\n", r.run,
                      static_cast<unsigned long long>(r.seed));
      else
        std::snprintf(line, sizeof line, "%d,%llu,0,%d,%.17g,%.17g,%.17g,%.17g,%.17g\n", r.run,
                      static_cast<unsigned long long>(r.seed), r.diverged ? 1 : 0,
                      r.errors.robot_position_rmse_m, r.errors.robot_heading_rmse_rad,
                      r.errors.robot_pose_nees, r.errors.landmark_position_rmse_m,
                      r.errors.landmark_position_nees);
      runs.stream() << line;
    }
    runs.commit();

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
