#pragma once
// ocslam-table: many JSON results (ocslam-replay --json, ocslam-montecarlo --json, merged
// studies) aggregated into one table of datasets x estimators with the mean, the standard
// deviation and the median of every metric over the runs of each pair, and the counts of failed
// and diverged runs, as Markdown, CSV, LaTeX or JSON (docs/outputs.md).
//   runs:    a replay result is one run of each of its estimators; a Monte-Carlo result gives
//            its per_run records (so ten 10-run studies aggregate as 100 runs, and the median
//            and the diverged count are those of the runs, not of the study means). A failed
//            run (health check) counts in `failed` and in no metric; a diverged one counts in
//            `diverged` and in the metrics. A Monte-Carlo run's CPU time is its study's
//            cpu_time_per_run_s.
//   dataset: the replay's input file name (its last path component) or the Monte-Carlo
//            scenario; results scored against different references are different rows.
//   mean:    exact sum / n (order-free); std: sample standard deviation (n - 1), absent
//            (null, "-") for n < 2. A metric a result has as null (not scored) is left out
//            of that metric's n.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ocslam::output {

struct TableMetric {
  const char* key;    ///< the JSON field
  const char* label;  ///< column heading with units
};
/// The aggregated metrics, in column order.
const std::vector<TableMetric>& tableMetrics();

struct MetricStats {
  int n = 0;
  double mean = 0, std = 0;  ///< std only when n >= 2
  double median = 0;         ///< the 0.5 quantile (type 7), when n >= 1
};

struct ResultRow {
  std::string dataset, reference, estimator;
  int runs = 0;                      ///< runs of this estimator (failed ones included)
  int failed = 0;                    ///< runs that failed a health check (in no metric)
  int diverged = 0;                  ///< Monte-Carlo runs flagged diverged (in the metrics)
  std::vector<MetricStats> metrics;  ///< one per tableMetrics()
};

struct ResultTable {
  std::vector<ResultRow> rows;  ///< in order of first appearance
  int results = 0;
};

/// Aggregates results (path, parsed JSON). Throws core::InputError ("file: what was expected")
/// for a JSON that is not an ocslam result (partials: use --merge).
ResultTable aggregateResults(const std::vector<std::pair<std::string, nlohmann::json>>& results);

std::string formatMarkdown(const ResultTable& table);
std::string formatCsv(const ResultTable& table);
std::string formatLatex(const ResultTable& table);
nlohmann::json toJson(const ResultTable& table);

}  // namespace ocslam::output
