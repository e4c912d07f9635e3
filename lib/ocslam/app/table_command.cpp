#include "ocslam/app/table_command.h"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <iostream>

#include "ocslam/app/app_main.h"
#include "ocslam/app/plot.h"
#include "ocslam/io/atomic_file.h"
#include "ocslam/io/json_file.h"
#include "ocslam/output/json_keys.h"
#include "ocslam/output/monte_carlo_files.h"
#include "ocslam/output/monte_carlo_partial.h"
#include "ocslam/output/replay_files.h"
#include "ocslam/output/result_table.h"
#include "ocslam/replay/monte_carlo_report.h"

namespace ocslam::app {
namespace {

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

}  // namespace

std::string formatResultTable(const std::vector<std::string>& inputs, const std::string& format) {
  const bool md = format == "md" || format == "markdown";
  if (!md && format != "csv" && format != "latex" && format != "json")
    throw UsageError("--table-format must be md, csv, latex or json");
  std::vector<std::pair<std::string, nlohmann::json>> results;
  for (const std::string& in : inputs) results.emplace_back(in, io::loadJsonFile(in));
  const output::ResultTable table = output::aggregateResults(results);
  return md                  ? output::formatMarkdown(table)
         : format == "csv"   ? output::formatCsv(table)
         : format == "latex" ? output::formatLatex(table)
                             : output::toJson(table).dump(2) + "\n";
}

int runTable(TableCommand c) {
  if (c.inputs.empty()) throw UsageError("no result files given");
  for (const std::string& in : c.inputs) io::registerInputPath(in);
  if (c.merge) return merge(c);
  if (!c.json_path.empty() || !c.out_dir.empty() || !c.plot_dir.empty())
    throw UsageError("--json, --out-dir and --plot go with --merge");
  const std::string text = formatResultTable(c.inputs, c.table_format);
  if (c.out_path.empty())
    std::cout << text;
  else
    io::writeFileAtomically(c.out_path, text);
  return kExitOk;
}

}  // namespace ocslam::app
