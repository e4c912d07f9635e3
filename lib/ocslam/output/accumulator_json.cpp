#include "ocslam/output/accumulator_json.h"

#include <climits>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "ocslam/output/json_keys.h"

namespace ocslam::output {
namespace {

using Sums = eval::MonteCarloAccumulator::Sums;

/// The per-step series of the sums and their keys.
struct Series {
  const char* key;
  std::vector<eval::ExactSum> Sums::*member;
};
constexpr Series kSeries[] = {
    {keys::kSumPositionSq, &Sums::position_sq},     {keys::kSumHeadingSq, &Sums::heading_sq},
    {keys::kSumPoseNees, &Sums::pose_nees},         {keys::kSumLandmarkSq, &Sums::landmark_sq},
    {keys::kSumLandmarkNees, &Sums::landmark_nees}, {keys::kSumPositionVar, &Sums::position_var},
    {keys::kSumHeadingVar, &Sums::heading_var}};

nlohmann::json sumJson(const eval::ExactSum& s) {
  nlohmann::json p = s.partials();
  if (!s.hasSpecial()) return p;
  const double v = s.special();
  return {{keys::kSumPartials, p},
          {keys::kSumSpecial, std::isnan(v) ? "nan"
                              : v > 0       ? "inf"
                                            : "-inf"}};
}

eval::ExactSum sumFromJson(const nlohmann::json& j, const std::string& what) {
  const nlohmann::json* partials = &j;
  double special = 0;
  bool has_special = false;
  if (j.is_object()) {
    if (!j.contains(keys::kSumPartials) || !j.contains(keys::kSumSpecial) ||
        !j[keys::kSumSpecial].is_string())
      throw std::invalid_argument(what + ": expected {\"" + keys::kSumPartials + "\": [...], \"" +
                                  keys::kSumSpecial + "\": ...}");
    partials = &j[keys::kSumPartials];
    const std::string sp = j[keys::kSumSpecial];
    if (sp == "inf")
      special = HUGE_VAL;
    else if (sp == "-inf")
      special = -HUGE_VAL;
    else if (sp == "nan")
      special = std::nan("");
    else
      throw std::invalid_argument(what + ": expected " + keys::kSumSpecial + " inf, -inf or nan");
    has_special = true;
  }
  if (!partials->is_array()) throw std::invalid_argument(what + ": expected an array of numbers");
  std::vector<double> v;
  for (const auto& x : *partials) {
    if (!x.is_number()) throw std::invalid_argument(what + ": expected an array of numbers");
    const double d = x.get<double>();
    if (!std::isfinite(d)) throw std::invalid_argument(what + ": expected finite partials");
    v.push_back(d);
  }
  return eval::ExactSum::fromParts(v, special, has_special);
}

}  // namespace

nlohmann::json accumulatorJson(const eval::MonteCarloAccumulator& accumulator) {
  const Sums s = accumulator.sums();
  nlohmann::json j;
  j[keys::kRuns] = s.runs;
  j[keys::kAccumulatorSteps] = s.position_sq.size();
  for (const Series& series : kSeries) {
    nlohmann::json a = nlohmann::json::array();
    for (const eval::ExactSum& sum : s.*series.member) a.push_back(sumJson(sum));
    j[keys::kAccumulatorSums][series.key] = std::move(a);
  }
  j[keys::kAccumulatorLandmarkRuns] = s.landmark_runs;
  return j;
}

eval::MonteCarloAccumulator accumulatorFromJson(const nlohmann::json& j) {
  // Counts are checked before they are narrowed to int (4294967300 must not wrap to 4).
  const auto isCount = [](const nlohmann::json& c, std::int64_t most) {
    if (c.is_number_unsigned()) return c.get<std::uint64_t>() <= static_cast<std::uint64_t>(most);
    return c.is_number_integer() && c.get<std::int64_t>() >= 0 && c.get<std::int64_t>() <= most;
  };
  const std::string runs_key = keys::kRuns, steps_key = keys::kAccumulatorSteps;
  if (!j.is_object() || !j.contains(keys::kRuns) || !isCount(j[keys::kRuns], INT_MAX))
    throw std::invalid_argument("accumulator: expected \"" + runs_key + "\" (a count)");
  if (!j.contains(keys::kAccumulatorSteps) || !j[keys::kAccumulatorSteps].is_number_unsigned())
    throw std::invalid_argument("accumulator: expected \"" + steps_key + "\" (a count)");
  Sums s;
  s.runs = j[keys::kRuns];
  const std::size_t n = j[keys::kAccumulatorSteps];
  if (s.runs == 0) return eval::MonteCarloAccumulator();
  if (!j.contains(keys::kAccumulatorSums) || !j[keys::kAccumulatorSums].is_object())
    throw std::invalid_argument(std::string("accumulator: expected \"") + keys::kAccumulatorSums +
                                "\"");
  const nlohmann::json& sums = j[keys::kAccumulatorSums];
  for (const Series& series : kSeries) {
    const std::string name = std::string(keys::kAccumulatorSums) + "." + series.key;
    const auto it = sums.find(series.key);
    if (it == sums.end() || !it->is_array() || it->size() != n)
      throw std::invalid_argument(name + ": expected an array of " + std::to_string(n) + " sums");
    std::vector<eval::ExactSum>& out = s.*series.member;
    for (std::size_t k = 0; k < n; ++k) {
      const std::string where = name + "[" + std::to_string(k) + "]";
      out.push_back(sumFromJson((*it)[k], where));
      // Sums of squares and of NEES: a negative or non-finite one is not a study's.
      const double v = out.back().value();
      if (!(std::isfinite(v) && v >= 0.0))
        throw std::invalid_argument(where +
                                    ": expected a finite, non-negative sum (of squares "
                                    "or NEES values)");
    }
  }
  const std::string landmark_runs = keys::kAccumulatorLandmarkRuns;
  const auto lm = j.find(keys::kAccumulatorLandmarkRuns);
  if (lm == j.end() || !lm->is_array() || lm->size() != n)
    throw std::invalid_argument(landmark_runs + ": expected an array of " + std::to_string(n) +
                                " counts");
  for (const auto& c : *lm) {
    if (!isCount(c, s.runs))
      throw std::invalid_argument(landmark_runs + ": expected counts between 0 and runs");
    s.landmark_runs.push_back(c.get<int>());
  }
  return eval::MonteCarloAccumulator::fromSums(std::move(s));
}

}  // namespace ocslam::output
