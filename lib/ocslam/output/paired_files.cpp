#include "ocslam/output/paired_files.h"

#include <cmath>
#include <map>

#include "ocslam/core/input_error.h"
#include "ocslam/output/json_keys.h"
#include "ocslam/output/monte_carlo_partial.h"

namespace ocslam::output {

const std::vector<DerivedMetric>& derivedMetrics() {
  static const std::vector<DerivedMetric> m = {
      {keys::kPoseNeesLogDistance, keys::kPoseNees, 3.0},
      {keys::kLandmarkNeesLogDistance, keys::kLandmarkNees, 2.0},
  };
  return m;
}

namespace {

/// Names from the files are cut short in messages.
std::string shortName(const std::string& s) { return s.substr(0, 40); }

/// The estimator `name` of a result's "filters" (exactly once), else an error listing them.
const nlohmann::json& findEstimator(const nlohmann::json& filters, const std::string& name,
                                    const std::string& path) {
  const nlohmann::json* found = nullptr;
  std::string names;
  for (const auto& f : filters) {
    if (!f.is_object() || !f.contains(keys::kName) || !f[keys::kName].is_string())
      throw core::InputError(path, 0, "expected every filter to have a \"name\"");
    const std::string n = f[keys::kName];
    names += (names.empty() ? "" : ", ") + shortName(n);
    if (n != name) continue;
    if (found)
      throw core::InputError(path, 0,
                             "expected each estimator once, found '" + shortName(name) + "' twice");
    found = &f;
  }
  if (!found)
    throw core::InputError(path, 0,
                           "expected estimator '" + shortName(name) +
                               "' (the file has: " + (names.empty() ? "none" : names) + ")");
  return *found;
}

/// The metric of one run that did not fail: a finite number (derived: from a positive NEES).
double metricValue(const nlohmann::json& record, const std::string& metric, const std::string& path,
                   const std::string& where) {
  std::string key = metric;
  const DerivedMetric* derived = nullptr;
  for (const DerivedMetric& d : derivedMetrics())
    if (metric == d.key) {
      derived = &d;
      key = d.from;
    }
  const auto it = record.find(key);
  if (it == record.end() || !it->is_number() || !std::isfinite(it->get<double>()))
    throw core::InputError(
        path, 0,
        where + ": expected \"" + shortName(key) + "\" to be a number (a run that did not fail)");
  const double v = it->get<double>();
  if (!derived) return v;
  if (!(v > 0))
    throw core::InputError(path, 0,
                           where + ": expected a positive \"" + key + "\" for " + derived->key);
  return std::abs(std::log(v / derived->dof));
}

/// One side of a pair from its record: failed, or the metric.
void fill(const nlohmann::json& record, bool failed, const std::string& metric,
          const std::string& path, const std::string& where, double* value, bool* failed_out) {
  *failed_out = failed;
  if (!failed) *value = metricValue(record, metric, path, where);
}

/// The per_run records of one estimator by run index.
std::map<long long, const nlohmann::json*> runsOf(const nlohmann::json& f, const std::string& name,
                                                  const std::string& path) {
  const auto per_run = f.find(keys::kPerRun);
  if (per_run == f.end() || !per_run->is_array())
    throw core::InputError(path, 0, shortName(name) + ": expected \"per_run\" records");
  std::map<long long, const nlohmann::json*> runs;
  for (const auto& r : *per_run) {
    if (!r.is_object() || !r.contains(keys::kRun) || !r[keys::kRun].is_number_integer() ||
        !r.contains(keys::kFailed) || !r[keys::kFailed].is_boolean())
      throw core::InputError(path, 0,
                             shortName(name) + ": expected per_run records with \"" + keys::kRun +
                                 "\" and \"" + keys::kFailed + "\"");
    if (!runs.emplace(r[keys::kRun].get<long long>(), &r).second)
      throw core::InputError(path, 0, shortName(name) + ": expected each run once");
  }
  return runs;
}

bool replayFailed(const nlohmann::json& f) {
  const auto it = f.find(keys::kFailure);
  return it != f.end() && !it->is_null();
}

}  // namespace

std::vector<eval::PairedSample> pairedSamples(
    const std::vector<std::pair<std::string, nlohmann::json>>& results, const std::string& a,
    const std::string& b, const std::string& metric) {
  std::vector<eval::PairedSample> samples;
  std::string first_path;
  bool first_monte_carlo = false;
  std::map<std::string, std::string> recordings;  // replay: recording (and robot) -> file
  for (const auto& [path, j] : results) {
    if (isPartialResult(j))
      throw core::InputError(path, 0,
                             "expected a result, not a partial (a shard's sums: partials are "
                             "merged into a result first)");
    if (!j.is_object() || !j.contains(keys::kFilters) || !j[keys::kFilters].is_array())
      throw core::InputError(path, 0,
                             "expected an ocslam result (JSON of ocslam-replay or "
                             "ocslam-montecarlo with \"filters\")");
    const nlohmann::json& fa = findEstimator(j[keys::kFilters], a, path);
    const nlohmann::json& fb = findEstimator(j[keys::kFilters], b, path);
    const bool monte_carlo = fa.contains(keys::kPerRun);
    if (monte_carlo != fb.contains(keys::kPerRun))
      throw core::InputError(path, 0, "expected per_run records for both estimators or neither");
    if (first_path.empty()) {
      first_path = path;
      first_monte_carlo = monte_carlo;
    } else if (monte_carlo != first_monte_carlo) {
      throw core::InputError(path, 0,
                             std::string("expected a ") +
                                 (first_monte_carlo ? "Monte-Carlo" : "replay") + " result like " +
                                 first_path + " (the two kinds cannot be mixed), found a " +
                                 (monte_carlo ? "Monte-Carlo" : "replay") + " result");
    }
    if (!monte_carlo) {
      if (!j.contains(keys::kInput) || !j[keys::kInput].is_string())
        throw core::InputError(path, 0, "expected the replay's \"input\" (a string)");
      std::string recording = j[keys::kInput];
      const auto robot = j.find(keys::kRobot);
      if (robot != j.end() && !robot->is_null()) recording += " (robot " + robot->dump() + ")";
      const auto [seen, fresh] = recordings.emplace(recording, path);
      if (!fresh)
        throw core::InputError(path, 0,
                               "expected each recording once, found " + shortName(recording) +
                                   " in " + seen->second + " too");
      eval::PairedSample s;
      fill(fa, replayFailed(fa), metric, path, shortName(a), &s.a, &s.failed_a);
      fill(fb, replayFailed(fb), metric, path, shortName(b), &s.b, &s.failed_b);
      samples.push_back(s);
      continue;
    }
    const auto runs_a = runsOf(fa, a, path), runs_b = runsOf(fb, b, path);
    bool same = runs_a.size() == runs_b.size();
    for (const auto& [run, record] : runs_a) same = same && runs_b.count(run);
    if (!same)
      throw core::InputError(path, 0,
                             "expected the same runs for " + shortName(a) + " and " + shortName(b));
    for (const auto& [run, ra] : runs_a) {
      const nlohmann::json& rb = *runs_b.at(run);
      const std::string at = " (run " + std::to_string(run) + ")";
      eval::PairedSample s;
      fill(*ra, (*ra)[keys::kFailed].get<bool>(), metric, path, shortName(a) + at, &s.a,
           &s.failed_a);
      fill(rb, rb[keys::kFailed].get<bool>(), metric, path, shortName(b) + at, &s.b, &s.failed_b);
      samples.push_back(s);
    }
  }
  return samples;
}

namespace {

nlohmann::json number(double v) {
  if (std::isnan(v)) return nullptr;
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

}  // namespace

nlohmann::json pairedComparisonJson(const std::string& a, const std::string& b,
                                    const std::string& metric, const eval::PairedComparison& c) {
  return {{keys::kPairedA, a},
          {keys::kPairedB, b},
          {keys::kPairedMetric, metric},
          {keys::kPairedCount, c.n},
          {keys::kPairedWins, c.wins},
          {keys::kPairedLosses, c.losses},
          {keys::kPairedTies, c.ties},
          {keys::kPairedFailedA, c.failed_a},
          {keys::kPairedFailedB, c.failed_b},
          {keys::kPairedEstimate, number(c.estimate)},
          {keys::kPairedCiLow, number(c.ci_low)},
          {keys::kPairedCiHigh, number(c.ci_high)},
          {keys::kPairedConfidence, c.confidence},
          {keys::kPairedSignP, c.sign_p},
          {keys::kPairedWilcoxonP, c.wilcoxon_p},
          {keys::kPairedWilcoxonMethod, c.wilcoxon_exact ? "exact" : "normal"}};
}

}  // namespace ocslam::output
