#pragma once
// The JSON readers of ocslam-table (docs/reliability.md): results (io::loadJsonFile, then
// output::aggregateResults) and partials (output::mergePartials, ocslam-table --merge), and a
// check of what they promise. Used by fuzz/loader_fuzz.h (the libFuzzer targets and the
// corpus-mutation test of tests/io/malformed_inputs_test.cpp).
//
// The promise: either a table (a merged study) whose every number is finite, or
// core::InputError whose message starts with the path of one of the files read and stays short
// (a hostile value is never echoed whole). Any other outcome is a finding.
//
// One input may hold several files, separated by a form feed (\f): `ocslam-table` reads many
// results and --merge many partials. A form feed is never part of valid JSON outside a string
// and never inside one, so no valid file is split.

#include <cmath>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "ocslam/core/input_error.h"
#include "ocslam/output/monte_carlo_files.h"
#include "ocslam/output/monte_carlo_partial.h"
#include "ocslam/output/result_table.h"
#include "ocslam/replay/monte_carlo_report.h"

namespace ocslam::fuzz {

/// The longest InputError message the JSON readers may give (paths included).
inline constexpr std::size_t kMaxJsonMessageChars = 400;

/// The files one input holds (see the top of this file): at most `max_files`, the last one
/// keeping the rest of the input.
inline std::vector<std::string_view> splitFiles(std::string_view in, std::size_t max_files = 4) {
  std::vector<std::string_view> files;
  while (files.size() + 1 < max_files) {
    const std::size_t ff = in.find('\f');
    if (ff == std::string_view::npos) break;
    files.push_back(in.substr(0, ff));
    in.remove_prefix(ff + 1);
  }
  files.push_back(in);
  return files;
}

/// "" if every number of the table is finite (and its formats can be written), else what is not.
inline std::string checkResultTable(const output::ResultTable& t) {
  for (const output::ResultRow& r : t.rows) {
    if (r.runs < 1) return r.estimator.substr(0, 40) + ": a row without runs";
    for (const output::MetricStats& s : r.metrics)
      if (s.n < 0 || s.n > r.runs || !std::isfinite(s.mean) || !std::isfinite(s.std))
        return r.estimator.substr(0, 40) + ": a mean or std that is not finite";
  }
  // The four formats ocslam-table prints (each must succeed; the JSON one is dumped as the app
  // does, which throws on a string that is not UTF-8).
  output::formatMarkdown(t);
  output::formatCsv(t);
  output::formatLatex(t);
  output::toJson(t).dump(2);
  return "";
}

/// "" if every number in `j` is finite; else the JSON pointer of the first that is not.
inline std::string firstNonFinite(const nlohmann::json& j, const std::string& at = "") {
  if (j.is_number_float()) return std::isfinite(j.get<double>()) ? "" : at.empty() ? "/" : at;
  if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      std::string bad = firstNonFinite(j[i], at + "/" + std::to_string(i));
      if (!bad.empty()) return bad;
    }
  } else if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      std::string bad = firstNonFinite(it.value(), at + "/" + it.key().substr(0, 40));
      if (!bad.empty()) return bad;
    }
  }
  return "";
}

inline std::string checkCurve(const std::vector<double>& v, const std::string& what) {
  for (double x : v)
    if (!std::isfinite(x)) return what + " is not finite";
  return "";
}

/// "" if the merged study prints, writes and plots only finite numbers (the table rows, the
/// result JSON of --json and the curves of --out-dir), else what is not finite.
inline std::string checkMergedStudy(const output::MergedStudy& m) {
  if (m.result.runs < 1) return "merged study without runs";
  std::string bad = firstNonFinite(output::monteCarloJson(m.study, m.result, m.threads));
  if (!bad.empty()) return "merged result JSON: " + bad + " is not finite";
  for (const eval::EstimatorReport& r : replay::monteCarloRows(m.result))
    if (!std::isfinite(r.work.cpu_time_s) ||
        !std::isfinite(r.accuracy.errors.robot_position_rmse_m) ||
        !std::isfinite(r.accuracy.errors.robot_heading_rmse_rad) ||
        !std::isfinite(r.accuracy.errors.robot_pose_nees) ||
        !std::isfinite(r.accuracy.errors.landmark_position_rmse_m) ||
        !std::isfinite(r.accuracy.errors.landmark_position_nees))
      return r.name + ": a table number is not finite";
  for (const replay::MonteCarloEstimatorResult& e : m.result.estimators)
    for (const eval::MonteCarloAccumulator* a : {&e.accumulator, &e.accumulator_without_diverged}) {
      if (a->runs() == 0) continue;
      for (const auto& [curve, what] : {std::pair{a->positionRmse(), "position RMSE"},
                                        {a->headingRmse(), "heading RMSE"},
                                        {a->poseNees(), "pose NEES"},
                                        {a->landmarkRmse(), "landmark RMSE"},
                                        {a->landmarkNees(), "landmark NEES"}}) {
        bad = checkCurve(curve, e.name + ": the " + what + " curve");
        if (!bad.empty()) return bad;
      }
    }
  return "";
}

/// "" if `e` names one of `files` first, with a line within it, and is at most
/// kMaxJsonMessageChars long; else what is wrong.
inline std::string checkJsonInputError(const core::InputError& e,
                                       const std::vector<std::string>& files,
                                       const std::vector<std::string_view>& contents) {
  const std::string what = e.what();
  if (what.size() > kMaxJsonMessageChars)
    return "InputError message of " + std::to_string(what.size()) +
           " characters: " + what.substr(0, 200) + "...";
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (e.file() != files[i]) continue;
    const std::string prefix =
        e.line() > 0 ? files[i] + ":" + std::to_string(e.line()) + ": " : files[i] + ": ";
    if (what.compare(0, prefix.size(), prefix) != 0 || what.size() <= prefix.size())
      return "InputError message does not start with 'file:line: ': " + what;
    std::size_t newlines = 0;
    for (char c : contents[i]) newlines += c == '\n';
    if (e.line() < 0 || static_cast<std::size_t>(e.line()) > newlines + 1)
      return "InputError names line " + std::to_string(e.line()) + " of a file with " +
             std::to_string(newlines) + " newlines: " + what;
    return "";
  }
  return "InputError names '" + e.file().substr(0, 200) + "', not an input: " + what;
}

}  // namespace ocslam::fuzz
