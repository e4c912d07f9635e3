#include "ocslam/output/result_table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "ocslam/core/input_error.h"
#include "ocslam/eval/exact_sum.h"
#include "ocslam/eval/run_statistics.h"
#include "ocslam/output/json_keys.h"

namespace ocslam::output {

using eval::ExactSum;

const std::vector<TableMetric>& tableMetrics() {
  static const std::vector<TableMetric> m = {
      {keys::kPositionRmse, "Position RMSE (m)"},
      {keys::kHeadingRmse, "Heading RMSE (rad)"},
      {keys::kPoseNees, "Pose NEES"},
      {keys::kLandmarkRmse, "Landmark RMSE (m)"},
      {keys::kLandmarkNees, "Landmark NEES"},
      {keys::kCpuTime, "CPU time (s)"},
  };
  return m;
}

namespace {

std::string datasetLabel(const nlohmann::json& j) {
  if (j.contains(keys::kScenario) && j[keys::kScenario].is_string()) return j[keys::kScenario];
  std::string input = j[keys::kInput];
  while (input.size() > 1 && input.back() == '/') input.pop_back();
  const std::string name = std::filesystem::path(input).filename().string();
  return name.empty() ? input : name;
}

}  // namespace

namespace {

// The mean and the sample standard deviation of finite numbers, finite whatever their size:
// computed on the numbers scaled by a power of two (exact) near the largest magnitude, so that
// neither the sum of values near 1.8e308 nor the squares of large deviations overflow.
void meanAndStd(const std::vector<double>& v, double* mean, double* std) {
  double largest = 0;
  for (double x : v) largest = std::max(largest, std::abs(x));
  const int e = largest > 0 ? std::ilogb(largest) : 0;
  ExactSum sum;
  for (double x : v) sum.add(std::scalbn(x, -e));
  const double n = static_cast<double>(v.size());
  const double scaled_mean = sum.value() / n;
  *mean = std::scalbn(scaled_mean, e);
  *std = 0;
  if (v.size() < 2) return;
  ExactSum sq;
  for (double x : v) {
    const double d = std::scalbn(x, -e) - scaled_mean;
    sq.add(d * d);
  }
  *std = std::scalbn(std::sqrt(sq.value() / (n - 1)), e);
}

}  // namespace

ResultTable aggregateResults(const std::vector<std::pair<std::string, nlohmann::json>>& results) {
  const auto& metrics = tableMetrics();
  struct Acc {
    std::vector<std::vector<double>> values;
  };
  ResultTable t;
  std::vector<Acc> accs;
  for (const auto& [path, j] : results) {
    if (j.is_object() && j.contains(keys::kFormat) && j[keys::kFormat] == keys::kPartialFormat)
      throw core::InputError(path, 0,
                             "expected a result, not a partial (a shard's sums: partials are "
                             "merged into a result first)");
    if (!j.is_object() || !j.contains(keys::kFilters) || !j[keys::kFilters].is_array() ||
        !((j.contains(keys::kInput) && j[keys::kInput].is_string()) ||
          (j.contains(keys::kScenario) && j[keys::kScenario].is_string())))
      throw core::InputError(
          path, 0,
          "expected an ocslam result (JSON of ocslam-replay or ocslam-montecarlo "
          "with \"input\" or \"scenario\" and \"filters\")");
    const std::string dataset = datasetLabel(j);
    const std::string reference = j.contains(keys::kReference) && j[keys::kReference].is_string()
                                      ? j[keys::kReference].get<std::string>()
                                      : "none";
    std::vector<std::string> names;  // of this result: each estimator is one run of its row
    for (const auto& f : j[keys::kFilters]) {
      if (!f.is_object() || !f.contains(keys::kName) || !f[keys::kName].is_string())
        throw core::InputError(path, 0, "expected every filter to have a \"name\"");
      const std::string name = f[keys::kName];
      for (const auto& other : j[keys::kFilters])
        if (&other != &f && other.is_object() && other.value(keys::kName, "") == name)
          throw core::InputError(
              path, 0, "expected each estimator once, found '" + name.substr(0, 40) + "' twice");
      std::size_t r = 0;
      while (r < t.rows.size() &&
             !(t.rows[r].dataset == dataset && t.rows[r].reference == reference &&
               t.rows[r].estimator == name))
        ++r;
      if (r == t.rows.size()) {
        t.rows.push_back(
            {dataset, reference, name, 0, 0, 0, std::vector<MetricStats>(metrics.size())});
        accs.push_back({std::vector<std::vector<double>>(metrics.size())});
      }
      // One metric of one run: absent or null is "not scored"; else a non-negative number.
      // (A structured binding cannot be captured in C++17: `file` names it for the lambda.)
      const std::string& file = path;
      const auto take = [&](const nlohmann::json& from, std::size_t m) {
        const auto it = from.find(metrics[m].key);
        if (it == from.end() || it->is_null()) return;
        // Every metric of the table (RMSE, NEES, CPU time) is a non-negative number.
        if (!it->is_number() || !(it->get<double>() >= 0.0))
          throw core::InputError(file, 0,
                                 name.substr(0, 40) + ": expected \"" + metrics[m].key +
                                     "\" to be a non-negative number");
        accs[r].values[m].push_back(it->get<double>());
      };
      const auto per_run = f.find(keys::kPerRun);
      if (per_run == f.end()) {  // a replay: one run
        ++t.rows[r].runs;
        const auto failure = f.find(keys::kFailure);
        if (failure != f.end() && !failure->is_null()) {
          ++t.rows[r].failed;
          continue;
        }
        for (std::size_t m = 0; m < metrics.size(); ++m) take(f, m);
        continue;
      }
      if (!per_run->is_array())
        throw core::InputError(path, 0, name.substr(0, 40) + ": expected \"per_run\" records");
      nlohmann::json cpu = nullptr;
      if (f.contains(keys::kCpuTimePerRun)) cpu = f[keys::kCpuTimePerRun];
      for (const auto& run : *per_run) {
        if (!run.is_object() || !run.contains(keys::kFailed) || !run[keys::kFailed].is_boolean())
          throw core::InputError(
              path, 0,
              name.substr(0, 40) + ": expected per_run records with \"" + keys::kFailed + "\"");
        ++t.rows[r].runs;
        if (run[keys::kFailed].get<bool>()) {
          ++t.rows[r].failed;
          continue;
        }
        if (run.value(keys::kDiverged, false)) ++t.rows[r].diverged;
        nlohmann::json record = run;
        record[keys::kCpuTime] = cpu;  // the study's per-run CPU time
        for (std::size_t m = 0; m < metrics.size(); ++m) take(record, m);
      }
    }
    ++t.results;
  }
  for (std::size_t r = 0; r < t.rows.size(); ++r)
    for (std::size_t m = 0; m < metrics.size(); ++m) {
      const std::vector<double>& v = accs[r].values[m];
      MetricStats& s = t.rows[r].metrics[m];
      s.n = static_cast<int>(v.size());
      if (s.n == 0) continue;
      meanAndStd(v, &s.mean, &s.std);
      s.median = eval::quantile(v, 0.5);
    }
  return t;
}

namespace {

std::string num(double v, const char* fmt = "%.4f") {
  char buf[64];
  if (std::isfinite(v) && std::abs(v) < 1e5 && (v == 0 || std::abs(v) >= 1e-3))
    std::snprintf(buf, sizeof buf, fmt, v);
  else
    std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string exact(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// Names come from the result files: each format escapes what it gives a meaning to, and no
// control character (a newline forging a row, a CR breaking a CSV line) survives
// (docs/reliability.md).
std::string printable(const std::string& s) {
  std::string out;
  for (char c : s) out += (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) ? ' ' : c;
  return out;
}

std::string markdownCell(const std::string& raw) {
  std::string out;
  for (char c : printable(raw)) {
    if (c == '|' || c == '\\')  // a cell ends at an unescaped '|'
      out += '\\';
    out += c;
  }
  return out;
}

std::string csvField(const std::string& raw) {
  const std::string s = printable(raw);
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string latexEscape(const std::string& raw) {
  std::string out;
  for (char c : printable(raw)) {
    if (c == '\\')
      out += "\\textbackslash{}";
    else if (c == '~')
      out += "\\textasciitilde{}";
    else if (c == '^')
      out += "\\textasciicircum{}";
    else {
      if (c == '_' || c == '&' || c == '%' || c == '#' || c == '$' || c == '{' || c == '}')
        out += '\\';
      out += c;
    }
  }
  return out;
}

}  // namespace

std::string formatMarkdown(const ResultTable& t) {
  std::ostringstream out;
  out << "| dataset | reference | estimator | runs | failed | diverged |";
  for (const auto& m : tableMetrics()) out << " " << m.label << " |";
  out << "\n|---|---|---|---:|---:|---:|";
  for (std::size_t m = 0; m < tableMetrics().size(); ++m) out << "---:|";
  out << "\n";
  for (const ResultRow& r : t.rows) {
    out << "| " << markdownCell(r.dataset) << " | " << markdownCell(r.reference) << " | "
        << markdownCell(r.estimator) << " | " << r.runs << " | " << r.failed << " | " << r.diverged
        << " |";
    for (const MetricStats& s : r.metrics) {
      if (s.n == 0)
        out << " - |";
      else if (s.n == 1)
        out << " " << num(s.mean) << " |";
      else
        out << " " << num(s.mean) << " ± " << num(s.std) << " (median " << num(s.median) << ") |";
    }
    out << "\n";
  }
  return out.str();
}

std::string formatCsv(const ResultTable& t) {
  std::ostringstream out;
  out << "dataset,reference,estimator,runs,failed,diverged";
  for (const auto& m : tableMetrics())
    out << "," << m.key << "_mean," << m.key << "_std," << m.key << "_median";
  out << "\n";
  for (const ResultRow& r : t.rows) {
    out << csvField(r.dataset) << "," << csvField(r.reference) << "," << csvField(r.estimator)
        << "," << r.runs << "," << r.failed << "," << r.diverged;
    for (const MetricStats& s : r.metrics)
      out << "," << (s.n ? exact(s.mean) : "") << "," << (s.n >= 2 ? exact(s.std) : "") << ","
          << (s.n ? exact(s.median) : "");
    out << "\n";
  }
  return out.str();
}

std::string formatLatex(const ResultTable& t) {
  std::ostringstream out;
  const std::size_t nm = tableMetrics().size();
  out << "% ocslam-table: mean $\\pm$ sample standard deviation over runs\n";
  out << "\\begin{tabular}{lllrrr" << std::string(nm, 'r') << "}\n\\toprule\n";
  out << "Dataset & Reference & Estimator & Runs & Failed & Diverged";
  for (const auto& m : tableMetrics()) out << " & " << latexEscape(m.label);
  out << " \\\\\n\\midrule\n";
  for (const ResultRow& r : t.rows) {
    out << latexEscape(r.dataset) << " & " << latexEscape(r.reference) << " & "
        << latexEscape(r.estimator) << " & " << r.runs << " & " << r.failed << " & " << r.diverged;
    for (const MetricStats& s : r.metrics) {
      if (s.n == 0)
        out << " & --";
      else if (s.n == 1)
        out << " & $" << num(s.mean) << "$";
      else
        out << " & $" << num(s.mean) << " \\pm " << num(s.std) << "$";
    }
    out << " \\\\\n";
  }
  out << "\\bottomrule\n\\end{tabular}\n";
  return out.str();
}

nlohmann::json toJson(const ResultTable& t) {
  nlohmann::json j;
  j["results"] = t.results;
  j["rows"] = nlohmann::json::array();
  for (const ResultRow& r : t.rows) {
    nlohmann::json row = {{"dataset", r.dataset},     {"reference", r.reference},
                          {"estimator", r.estimator}, {"runs", r.runs},
                          {"failed", r.failed},       {"diverged", r.diverged}};
    for (std::size_t m = 0; m < r.metrics.size(); ++m) {
      const MetricStats& s = r.metrics[m];
      row[tableMetrics()[m].key] = {
          {"n", s.n},
          {"mean", s.n ? nlohmann::json(s.mean) : nlohmann::json(nullptr)},
          {"std", s.n >= 2 ? nlohmann::json(s.std) : nlohmann::json(nullptr)},
          {"median", s.n ? nlohmann::json(s.median) : nlohmann::json(nullptr)}};
    }
    j["rows"].push_back(row);
  }
  return j;
}

}  // namespace ocslam::output
