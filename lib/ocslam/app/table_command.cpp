#include "ocslam/app/table_command.h"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "ocslam/app/app_main.h"
#include "ocslam/app/plot.h"
#include "ocslam/core/input_error.h"
#include "ocslam/io/atomic_file.h"
#include "ocslam/io/json_file.h"
#include "ocslam/output/json_keys.h"
#include "ocslam/output/monte_carlo_files.h"
#include "ocslam/output/monte_carlo_partial.h"
#include "ocslam/output/paired_files.h"
#include "ocslam/output/replay_files.h"
#include "ocslam/output/result_table.h"
#include "ocslam/replay/monte_carlo_report.h"

namespace ocslam::app {
namespace {

/// The result files (path, JSON). A partial among them is refused here, where the flag that
/// merges partials can be named (the readers of output/ refuse it too, in their own terms).
std::vector<std::pair<std::string, nlohmann::json>> loadResults(
    const std::vector<std::string>& inputs) {
  std::vector<std::pair<std::string, nlohmann::json>> results;
  for (const std::string& in : inputs) {
    results.emplace_back(in, io::loadJsonFile(in));
    if (output::isPartialResult(results.back().second))
      throw core::InputError(in, 0,
                             "expected a result, not a partial (merge partials with --merge)");
  }
  return results;
}

int merge(TableCommand& c) {
  if (!c.out_path.empty() || c.table_format_given)
    throw UsageError("--merge prints the study's table; use --json/--out-dir for files");
  const output::MergedStudy m = output::mergePartials(c.inputs);
  const std::uint64_t seed = m.study.value(output::keys::kSeed, std::uint64_t{0});
  std::cout << eval::formatTable(
      replay::monteCarloHeading(m.title, m.result.runs, seed, m.result.wall_time_s),
      replay::monteCarloRows(m.result));
  std::cout.flush();
  spdlog::info("merged {} partial results ({} runs)", m.partials, m.result.runs);
  if (!c.plot_dir.empty()) {
    std::filesystem::create_directories(c.plot_dir);
    if (c.out_dir.empty()) c.out_dir = c.plot_dir;
  }
  if (!c.out_dir.empty()) std::filesystem::create_directories(c.out_dir);
  {
    io::OutputBatch batch;  // the JSON and the curves appear together
    if (!c.json_path.empty())
      output::writeJson(c.json_path, output::monteCarloJson(m.study, m.result, m.threads));
    if (!c.out_dir.empty()) output::writeMonteCarloCurves(c.out_dir, m.result);
    logWritten(batch.commit());
  }
  if (c.plot_dir.empty()) return kExitOk;
  return runPlotScript(
      toolsDir(), {"montecarlo", "--curves", c.out_dir, "--runs", std::to_string(m.result.runs),
                   "--out", c.plot_dir, "--title", m.title});
}

/// A number of the --compare table: 4 significant digits; "inf", "-inf"; "-" for none.
std::string cell(const nlohmann::json& v, const char* format = "%.4g") {
  if (v.is_string()) return v.get<std::string>();
  if (!v.is_number()) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v.get<double>());
  return buf;
}

/// A name in a Markdown cell: no '|' or control character can break the row.
std::string markdownCell(const std::string& raw) {
  std::string out;
  for (char c : raw) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
    if (c == '|' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

int compare(const TableCommand& c) {
  if (c.merge) throw UsageError("--compare and --merge are exclusive");
  if (c.table_format_given || !c.out_dir.empty() || !c.plot_dir.empty())
    throw UsageError("--table-format, --out-dir and --plot do not go with --compare");
  const std::size_t comma = c.compare.find(',');
  const std::string a = c.compare.substr(0, comma);
  const std::string b = comma == std::string::npos ? "" : c.compare.substr(comma + 1);
  if (a.empty() || b.empty() || b.find(',') != std::string::npos || a == b)
    throw UsageError("--compare must be two different estimators A,B (e.g. std-ekf,oc-ukf)");
  const std::vector<std::pair<std::string, nlohmann::json>> results = loadResults(c.inputs);
  const std::vector<std::string> metrics =
      c.metrics.empty() ? std::vector<std::string>{output::keys::kPositionRmse} : c.metrics;
  std::vector<nlohmann::json> records;
  for (const std::string& metric : metrics) {
    const eval::PairedComparison r =
        eval::comparePaired(output::pairedSamples(results, a, b, metric), c.confidence);
    records.push_back(output::pairedComparisonJson(a, b, metric, r));
  }
  const std::string table = formatPairedTable(records);
  {
    io::OutputBatch batch;  // the table file and the JSON appear together
    if (!c.out_path.empty()) io::writeFileAtomically(c.out_path, table);
    if (!c.json_path.empty())
      io::writeFileAtomically(c.json_path, nlohmann::json(records).dump(2) + "\n");
    logWritten(batch.commit());
  }
  if (c.out_path.empty()) std::cout << table;
  return kExitOk;
}

}  // namespace

std::string formatPairedTable(const std::vector<nlohmann::json>& records) {
  std::ostringstream out;
  const double confidence = records.empty() ? 0.95 : records.front().value("confidence", 0.95);
  out << "Paired comparison: d = B - A per pair (lower is better, so d > 0: A better; a failed "
         "run loses); Hodges-Lehmann estimate of d with its "
      << cell(100 * confidence, "%g") << " % interval (docs/statistics.md)\n\n";
  out << "| A | B | metric | n | wins/losses/ties | failed A/B | HL estimate [CI] | sign p | "
         "Wilcoxon p |\n|---|---|---|---:|---:|---:|---|---:|---:|\n";
  for (const nlohmann::json& r : records) {
    out << "| " << markdownCell(r.at("a").get<std::string>()) << " | "
        << markdownCell(r.at("b").get<std::string>()) << " | "
        << markdownCell(r.at("metric").get<std::string>()) << " | " << r.at("n").get<int>() << " | "
        << r.at("wins").get<int>() << "/" << r.at("losses").get<int>() << "/"
        << r.at("ties").get<int>() << " | " << r.at("failed_a").get<int>() << "/"
        << r.at("failed_b").get<int>() << " | " << cell(r.at("estimate")) << " ["
        << cell(r.at("ci_low")) << ", " << cell(r.at("ci_high")) << "] | "
        << cell(r.at("sign_p"), "%.3g") << " | " << cell(r.at("wilcoxon_p"), "%.3g") << " ("
        << r.at("wilcoxon_method").get<std::string>() << ") |\n";
  }
  return out.str();
}

std::string formatResultTable(const std::vector<std::string>& inputs, const std::string& format) {
  const bool md = format == "md" || format == "markdown";
  if (!md && format != "csv" && format != "latex" && format != "json")
    throw UsageError("--table-format must be md, csv, latex or json");
  const output::ResultTable table = output::aggregateResults(loadResults(inputs));
  return md                  ? output::formatMarkdown(table)
         : format == "csv"   ? output::formatCsv(table)
         : format == "latex" ? output::formatLatex(table)
                             : output::toJson(table).dump(2) + "\n";
}

int runTable(TableCommand c) {
  if (c.inputs.empty()) throw UsageError("no result files given");
  for (const std::string& in : c.inputs) io::registerInputPath(in);
  if (!c.compare.empty()) return compare(c);
  if (c.merge) return merge(c);
  if (!c.json_path.empty() || !c.out_dir.empty() || !c.plot_dir.empty())
    throw UsageError("--json, --out-dir and --plot go with --merge (--json: or --compare)");
  if (!c.metrics.empty() || c.confidence != 0.95)
    throw UsageError("--metric and --confidence go with --compare");
  const std::string text = formatResultTable(c.inputs, c.table_format);
  if (c.out_path.empty())
    std::cout << text;
  else
    io::writeFileAtomically(c.out_path, text);
  return kExitOk;
}

}  // namespace ocslam::app
