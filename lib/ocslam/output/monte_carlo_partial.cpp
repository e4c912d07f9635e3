#include "ocslam/output/monte_carlo_partial.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <type_traits>

#include "ocslam/core/input_error.h"
#include "ocslam/io/atomic_file.h"
#include "ocslam/io/json_file.h"
#include "ocslam/output/accumulator_json.h"
#include "ocslam/output/json_keys.h"
#include "ocslam/output/monte_carlo_files.h"

namespace ocslam::output {

using replay::MonteCarloEstimatorResult;
using replay::MonteCarloResult;
using replay::Shard;

nlohmann::json partialJson(const nlohmann::json& study, const std::string& title,
                           const Shard& shard, const MonteCarloResult& result, int threads) {
  nlohmann::json j;
  j[keys::kFormat] = keys::kPartialFormat;
  j[keys::kVersion] = keys::kPartialVersion;
  j[keys::kStudy] = study;
  j[keys::kTitle] = title;
  j[keys::kShard] = {{keys::kShardIndex, shard.index},
                     {keys::kShardCount, shard.count},
                     {keys::kFirstRun, result.first_run},
                     {keys::kRuns, result.runs}};
  j[keys::kStepTimes] = result.step_times;
  j[keys::kWallTime] = result.wall_time_s;
  j[keys::kThreads] = threads;
  j[keys::kFilters] = nlohmann::json::array();
  for (const auto& e : result.estimators) {
    nlohmann::json per_run = nlohmann::json::array();
    for (const replay::RunRecord& r : e.per_run) per_run.push_back(runRecordJson(r));
    j[keys::kFilters].push_back(
        {{keys::kName, e.name},
         {keys::kCpuTime, e.cpu_time_s},
         {keys::kOutliersRejected, e.outliers_rejected},
         {keys::kCholeskyJitters, e.cholesky_jitters},
         {keys::kFailedRuns, e.failed_runs},
         {keys::kDivergedRuns, e.diverged_runs},
         {keys::kPerRun, per_run},
         {keys::kAccumulator, accumulatorJson(e.accumulator)},
         {keys::kAccumulatorWithoutDiverged, accumulatorJson(e.accumulator_without_diverged)}});
  }
  return j;
}

bool isPartialResult(const nlohmann::json& j) {
  return j.is_object() && j.contains(keys::kFormat) && j[keys::kFormat] == keys::kPartialFormat;
}

void writePartial(const std::string& path, const nlohmann::json& partial) {
  io::writeFileAtomically(path, partial.dump() + "\n");
}

namespace {

struct Partial {
  std::string path;
  nlohmann::json study;
  std::string title;
  MonteCarloResult result;
  int threads = 0;
};

template <class T>
T field(const nlohmann::json& j, const char* key, const std::string& path,
        const std::string& what) {
  const auto it = j.find(key);
  if (it == j.end())
    throw core::InputError(path, 0, "expected \"" + std::string(key) + "\" (" + what + ")");
  const auto bad = [&] {
    return core::InputError(path, 0, "expected \"" + std::string(key) + "\" to be " + what);
  };
  // Strict: an integer field must hold an integer in range (not 1.9, not 4294967300 for an
  // int), a number field a finite number, a flag a boolean (docs/reliability.md).
  if constexpr (std::is_same_v<T, bool>) {
    if (!it->is_boolean()) throw bad();
  } else if constexpr (std::is_integral_v<T>) {
    if (!it->is_number_integer()) throw bad();
    if constexpr (std::is_unsigned_v<T>) {
      if (!it->is_number_unsigned()) throw bad();
    } else {
      const std::int64_t v = it->get<std::int64_t>();
      if (it->is_number_unsigned() &&
          it->get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<T>::max()))
        throw bad();
      if (v < std::numeric_limits<T>::min() || v > std::numeric_limits<T>::max()) throw bad();
    }
  } else if constexpr (std::is_floating_point_v<T>) {
    if (!it->is_number() || !std::isfinite(it->get<double>())) throw bad();
  }
  try {
    return it->get<T>();
  } catch (const nlohmann::json::exception&) {
    throw bad();
  }
}

/// Refuses an estimator name from a file that could not be one (it becomes a file name of
/// --out-dir and a table column): [a-z0-9][a-z0-9.-]*, 1 to 64 characters
/// (docs/reliability.md).
void checkEstimatorName(const std::string& name, const std::string& path) {
  const auto allowed = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '.';
  };
  const bool ok = !name.empty() && name.size() <= 64 && name[0] != '-' && name[0] != '.' &&
                  std::all_of(name.begin(), name.end(), allowed);
  if (!ok)
    throw core::InputError(path, 0,
                           "expected estimator names of letters a-z, digits, '-' and '.' (not "
                           "first), found '" +
                               name.substr(0, 40) + "'");
}

/// Refuses statistics whose table numbers or curves would not be finite: finite sums near the
/// largest double overflow when they are averaged over steps or merged (docs/reliability.md).
void requireFiniteStatistics(const MonteCarloEstimatorResult& e, const std::string& path) {
  bool ok = std::isfinite(e.cpu_time_s);
  for (const eval::MonteCarloAccumulator* a : {&e.accumulator, &e.accumulator_without_diverged}) {
    if (!ok || a->runs() == 0) continue;
    const eval::ErrorSummary s = a->summary();
    ok = std::isfinite(s.robot_position_rmse_m) && std::isfinite(s.robot_heading_rmse_rad) &&
         std::isfinite(s.robot_pose_nees) && std::isfinite(s.landmark_position_rmse_m) &&
         std::isfinite(s.landmark_position_nees);
    for (const std::vector<double>& curve :
         {a->positionRmse(), a->headingRmse(), a->poseNees(), a->landmarkRmse(), a->landmarkNees()})
      ok = ok && std::all_of(curve.begin(), curve.end(), [](double v) { return std::isfinite(v); });
  }
  if (!ok)
    throw core::InputError(path, 0,
                           e.name +
                               ": expected sums and times whose totals and means are finite "
                               "numbers");
}

Partial loadPartialFields(const std::string& path, const nlohmann::json& j) {
  if (!isPartialResult(j))
    throw core::InputError(path, 0,
                           std::string("expected a partial result (\"format\": \"") +
                               keys::kPartialFormat +
                               "\", what ocslam-montecarlo writes for one shard)");
  if (field<int>(j, keys::kVersion, path, "an integer") != keys::kPartialVersion)
    throw core::InputError(path, 0, "expected version " + std::to_string(keys::kPartialVersion));
  Partial p;
  p.path = path;
  p.study = j.contains(keys::kStudy) && j[keys::kStudy].is_object()
                ? j[keys::kStudy]
                : throw core::InputError(path, 0, "expected a \"study\" object");
  const auto runs = p.study.find(keys::kRuns);
  if (runs == p.study.end() || !runs->is_number_integer() || runs->get<std::int64_t>() < 1 ||
      runs->get<std::int64_t>() > std::numeric_limits<int>::max())
    throw core::InputError(path, 0, "expected study.runs (the study's run count, 1 or more)");
  p.title = field<std::string>(j, keys::kTitle, path, "a string");
  const nlohmann::json shard = field<nlohmann::json>(j, keys::kShard, path, "an object");
  p.result.first_run = field<int>(shard, keys::kFirstRun, path, "a run index");
  p.result.runs = field<int>(shard, keys::kRuns, path, "a run count");
  if (p.result.first_run < 0 || p.result.runs < 0)
    throw core::InputError(path, 0, "expected a non-negative first_run and runs");
  p.result.step_times = field<std::vector<double>>(j, keys::kStepTimes, path, "an array of times");
  p.result.wall_time_s = field<double>(j, keys::kWallTime, path, "a number");
  p.threads = field<int>(j, keys::kThreads, path, "an integer");
  if (p.result.wall_time_s < 0 || p.threads < 1)
    throw core::InputError(path, 0, "expected wall_time_s >= 0 and threads >= 1");
  const nlohmann::json filters = field<nlohmann::json>(j, keys::kFilters, path, "an array");
  if (!filters.is_array()) throw core::InputError(path, 0, "expected \"filters\" to be an array");
  for (const auto& f : filters) {
    MonteCarloEstimatorResult e;
    e.name = field<std::string>(f, keys::kName, path, "a string");
    checkEstimatorName(e.name, path);
    for (const auto& other : p.result.estimators)
      if (other.name == e.name)
        throw core::InputError(path, 0,
                               "expected each estimator once, found '" + e.name + "' twice");
    e.cpu_time_s = field<double>(f, keys::kCpuTime, path, "a number");
    e.outliers_rejected = field<long long>(f, keys::kOutliersRejected, path, "an integer");
    e.cholesky_jitters = field<long long>(f, keys::kCholeskyJitters, path, "an integer");
    e.failed_runs = field<int>(f, keys::kFailedRuns, path, "an integer");
    if (e.cpu_time_s < 0 || e.outliers_rejected < 0 || e.cholesky_jitters < 0 || e.failed_runs < 0)
      throw core::InputError(path, 0,
                             e.name + ": expected non-negative times, counters and failed_runs");
    try {
      e.accumulator =
          accumulatorFromJson(field<nlohmann::json>(f, keys::kAccumulator, path, "an object"));
    } catch (const std::invalid_argument& ex) {
      throw core::InputError(path, 0, e.name + ": " + ex.what());
    }
    if (e.accumulator.runs() + e.failed_runs != p.result.runs)
      throw core::InputError(path, 0,
                             e.name + ": expected scored + failed runs = the shard's " +
                                 std::to_string(p.result.runs) + " runs");
    e.diverged_runs = field<int>(f, keys::kDivergedRuns, path, "an integer");
    try {
      e.accumulator_without_diverged = accumulatorFromJson(
          field<nlohmann::json>(f, keys::kAccumulatorWithoutDiverged, path, "an object"));
    } catch (const std::invalid_argument& ex) {
      throw core::InputError(path, 0, e.name + ": " + ex.what());
    }
    const nlohmann::json per_run = field<nlohmann::json>(f, keys::kPerRun, path, "an array");
    if (!per_run.is_array() || static_cast<int>(per_run.size()) != p.result.runs)
      throw core::InputError(path, 0, e.name + ": expected one per_run record per run");
    int failed = 0, diverged = 0;
    for (std::size_t i = 0; i < per_run.size(); ++i) {
      const nlohmann::json& rj = per_run[i];
      replay::RunRecord r;
      r.run = field<int>(rj, keys::kRun, path, "a run index");
      if (r.run != p.result.first_run + static_cast<int>(i))
        throw core::InputError(path, 0, e.name + ": expected per_run records in run order");
      r.seed = field<std::uint64_t>(rj, keys::kSeed, path, "a seed");
      r.failed = field<bool>(rj, keys::kFailed, path, "true or false");
      r.diverged = field<bool>(rj, keys::kDiverged, path, "true or false");
      // The run's CPU time: absent or null in partials written before it was recorded.
      if (rj.contains(keys::kCpuTime) && !rj[keys::kCpuTime].is_null()) {
        r.cpu_time_s = field<double>(rj, keys::kCpuTime, path, "a number");
        if (!(*r.cpu_time_s >= 0))
          throw core::InputError(path, 0, e.name + ": expected a non-negative per_run cpu_time_s");
      }
      if (!r.failed) {
        r.errors.robot_position_rmse_m = field<double>(rj, keys::kPositionRmse, path, "a number");
        r.errors.robot_heading_rmse_rad = field<double>(rj, keys::kHeadingRmse, path, "a number");
        r.errors.robot_pose_nees = field<double>(rj, keys::kPoseNees, path, "a number");
        r.errors.landmark_position_rmse_m =
            field<double>(rj, keys::kLandmarkRmse, path, "a number");
        r.errors.landmark_position_nees = field<double>(rj, keys::kLandmarkNees, path, "a number");
        r.errors.robot_position_sigma_m = field<double>(rj, keys::kPositionSigma, path, "a number");
        r.errors.robot_heading_sigma_rad = field<double>(rj, keys::kHeadingSigma, path, "a number");
        // RMSE and NEES values are non-negative (and their quantiles then finite).
        for (double v : {r.errors.robot_position_rmse_m, r.errors.robot_heading_rmse_rad,
                         r.errors.robot_pose_nees, r.errors.landmark_position_rmse_m,
                         r.errors.landmark_position_nees, r.errors.robot_position_sigma_m,
                         r.errors.robot_heading_sigma_rad})
          if (v < 0)
            throw core::InputError(path, 0, e.name + ": expected non-negative per_run metrics");
      }
      failed += r.failed;
      diverged += r.diverged;
      e.per_run.push_back(r);
    }
    if (failed != e.failed_runs || diverged != e.diverged_runs ||
        e.accumulator_without_diverged.runs() + diverged != e.accumulator.runs())
      throw core::InputError(path, 0,
                             e.name +
                                 ": expected per_run, failed_runs, diverged_runs and the "
                                 "accumulators to agree");
    requireFiniteStatistics(e, path);
    p.result.estimators.push_back(std::move(e));
  }
  return p;
}

Partial loadPartial(const std::string& path) {
  const nlohmann::json j = io::loadJsonFile(path);
  try {
    return loadPartialFields(path, j);
  } catch (const nlohmann::json::exception& e) {  // a field of an unexpected type
    throw core::InputError(path, 0, std::string("expected a partial result (") + e.what() + ")");
  }
}

}  // namespace

MergedStudy mergePartials(const std::vector<std::string>& paths) {
  if (paths.empty()) throw std::invalid_argument("no partial results to merge");
  std::vector<Partial> parts;
  for (const std::string& path : paths) parts.push_back(loadPartial(path));
  std::stable_sort(parts.begin(), parts.end(), [](const Partial& a, const Partial& b) {
    return a.result.first_run < b.result.first_run;
  });
  const Partial& first = parts.front();
  MergedStudy m;
  m.study = first.study;
  m.title = first.title;
  m.partials = static_cast<int>(parts.size());
  const int total = m.study[keys::kRuns].get<int>();  // checked by loadPartial

  MonteCarloResult& r = m.result;
  r.runs = total;
  for (const auto& e : first.result.estimators) {
    MonteCarloEstimatorResult empty;
    empty.name = e.name;
    r.estimators.push_back(std::move(empty));
  }
  int next = 0;  // the run ranges, in order, must tile [0, total)
  for (const Partial& p : parts) {
    if (p.study != m.study || p.title != m.title)
      throw core::InputError(p.path, 0,
                             "expected a partial of the same study as " + first.path + " (study " +
                                 first.study.dump().substr(0, 120) + ")");
    if (p.result.first_run != next)
      throw core::InputError(p.path, 0,
                             p.result.first_run < next
                                 ? "expected runs disjoint from the other partials' (run " +
                                       std::to_string(p.result.first_run) + " is covered twice)"
                                 : "expected the runs " + std::to_string(next) + ".." +
                                       std::to_string(p.result.first_run - 1) +
                                       " in some partial (missing)");
    next += p.result.runs;
    if (p.result.estimators.size() != r.estimators.size())
      throw core::InputError(p.path, 0, "expected the same estimators as " + first.path);
    if (p.result.runs == 0) continue;
    if (r.step_times.empty()) r.step_times = p.result.step_times;  // the first run's, as unsharded
    for (std::size_t i = 0; i < r.estimators.size(); ++i) {
      const MonteCarloEstimatorResult& src = p.result.estimators[i];
      MonteCarloEstimatorResult& dst = r.estimators[i];
      if (src.name != dst.name)
        throw core::InputError(p.path, 0, "expected the same estimators as " + first.path);
      try {
        dst.accumulator.merge(src.accumulator);
      } catch (const std::invalid_argument& ex) {
        throw core::InputError(p.path, 0, src.name + ": " + ex.what());
      }
      dst.cpu_time_s += src.cpu_time_s;
      if (__builtin_add_overflow(dst.outliers_rejected, src.outliers_rejected,
                                 &dst.outliers_rejected) ||
          __builtin_add_overflow(dst.cholesky_jitters, src.cholesky_jitters, &dst.cholesky_jitters))
        throw core::InputError(p.path, 0, src.name + ": expected counters whose totals fit");
      dst.failed_runs += src.failed_runs;
      dst.diverged_runs += src.diverged_runs;
      try {
        dst.accumulator_without_diverged.merge(src.accumulator_without_diverged);
      } catch (const std::invalid_argument& ex) {
        throw core::InputError(p.path, 0, src.name + ": " + ex.what());
      }
      dst.per_run.insert(dst.per_run.end(), src.per_run.begin(), src.per_run.end());
      requireFiniteStatistics(dst, p.path);
    }
    r.wall_time_s += p.result.wall_time_s;
    if (!std::isfinite(r.wall_time_s))
      throw core::InputError(p.path, 0, "expected wall times whose total is finite");
    m.threads = std::max(m.threads, p.threads);
  }
  if (next != total)
    throw core::InputError(parts.back().path, 0,
                           "expected partials covering all " + std::to_string(total) +
                               " runs of the study (runs " + std::to_string(next) + ".." +
                               std::to_string(total - 1) + " are missing)");
  return m;
}

}  // namespace ocslam::output
