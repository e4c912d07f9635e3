#pragma once
// ocslam-table's work (docs/cli.md): one table from many result files (output/result_table.h)
// or, with --merge, the merge of a sharded Monte-Carlo study's partials
// (output/monte_carlo_partial.h) into the table, JSON and curves of one unsharded run, or,
// with --compare A,B, the paired comparison of two estimators over the results' runs
// (eval/paired_comparison.h, output/paired_files.h; docs/statistics.md).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ocslam::app {

struct TableCommand {
  std::vector<std::string> inputs;
  bool merge = false;
  std::string table_format = "md";  ///< md | csv | latex | json ("markdown" = md)
  bool table_format_given = false;
  std::string out_path;                      ///< the table file (empty: stdout)
  std::string json_path, out_dir, plot_dir;  ///< --merge only (--json: --compare too)
  std::string compare;                       ///< "A,B": compare estimator A with B
  std::vector<std::string> metrics;          ///< --compare's metrics (none: position RMSE)
  double confidence = 0.95;                  ///< --compare's interval level, in (0, 1)
};

/// The table in `format` (md, markdown, csv, latex, json); throws UsageError for another.
std::string formatResultTable(const std::vector<std::string>& inputs, const std::string& format);

/// The --compare table: one row per metric of `records` (output::pairedComparisonJson).
std::string formatPairedTable(const std::vector<nlohmann::json>& records);

/// Runs the command; returns the exit status.
int runTable(TableCommand command);

}  // namespace ocslam::app
