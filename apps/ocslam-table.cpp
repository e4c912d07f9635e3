// ocslam-table: aggregates JSON results of ocslam-replay / ocslam-montecarlo (datasets x
// estimators x runs) into one table with the mean and standard deviation over runs, as
// Markdown, CSV, LaTeX or JSON; with --merge, combines the partial results of a sharded
// Monte-Carlo study (ocslam-montecarlo --shard K/N --partial) into exactly the table, JSON and
// curves one unsharded run gives (docs/sharding.md).

#include <boost/program_options.hpp>
#include <filesystem>
#include <iostream>

#include "ocslam/app/app_main.h"
#include "ocslam/app/plot.h"
#include "ocslam/eval/result_table.h"
#include "ocslam/io/atomic_file.h"
#include "ocslam/io/json_file.h"
#include "ocslam/replay/monte_carlo_partial.h"
#include "ocslam/replay/monte_carlo_report.h"

namespace po = boost::program_options;
using namespace ocslam;

int main(int argc, char** argv) {
  return app::runMain("ocslam-table", [&]() -> int {
    std::vector<std::string> inputs;
    std::string format = "markdown", out_path, json_path, csv_dir, plot_dir;
    po::options_description desc(
        "ocslam-table: one table from many ocslam JSON results, or the merge of a sharded "
        "Monte-Carlo study\n\n"
        "Usage: ocslam-table RESULT.json... [--format markdown|csv|latex|json] [--out FILE]\n"
        "       ocslam-table --merge PARTIAL.json... [--json OUT] [--csv-dir DIR] [--plot DIR]\n\n"
        "Rows are dataset (replay input file name or Monte-Carlo scenario) x reference x "
        "estimator;\ncells are the mean and sample standard deviation over the results given.\n\n"
        "Options");
    desc.add_options()("help,h", "print this help")(
        "format", po::value(&format)->default_value("markdown"), "markdown | csv | latex | json")(
        "out,o", po::value(&out_path), "write the table to this file instead of stdout")(
        "merge", "the inputs are partial results of one sharded study: merge them")(
        "json,j", po::value(&json_path),
        "--merge: write the merged study's JSON (as ocslam-montecarlo --json)")(
        "csv-dir", po::value(&csv_dir),
        "--merge: write the per-step curves (as ocslam-montecarlo)")(
        "plot", po::value(&plot_dir), "--merge: draw the NEES/RMSE figures into DIR")(
        "inputs", po::value(&inputs), "result files");
    po::positional_options_description pos;
    pos.add("inputs", -1);
    po::variables_map vm;
    po::store(po::command_line_parser(argc, argv).options(desc).positional(pos).run(), vm);
    if (vm.count("help")) {
      std::cout << desc << "\n";
      return app::kExitOk;
    }
    po::notify(vm);
    if (inputs.empty()) throw app::UsageError("no result files given");
    for (const std::string& in : inputs) io::registerInputPath(in);

    if (vm.count("merge")) {
      if (!out_path.empty() || !vm["format"].defaulted())
        throw app::UsageError("--merge prints the study's table; use --json/--csv-dir for files");
      const replay::MergedStudy m = replay::mergePartials(inputs);
      const std::uint64_t seed = m.study.value("seed", std::uint64_t{0});
      std::cout << eval::formatTable(
          replay::monteCarloHeading(m.title, m.result.runs, seed, m.result.wall_time_s),
          replay::monteCarloRows(m.result));
      std::cerr << "merged " << m.partials << " partial results (" << m.result.runs << " runs)\n";
      if (!json_path.empty())
        io::writeFileAtomically(
            json_path, replay::monteCarloJson(m.study, m.result, m.threads).dump(2) + "\n");
      if (!plot_dir.empty()) {
        std::filesystem::create_directories(plot_dir);
        if (csv_dir.empty()) csv_dir = plot_dir;
      }
      if (!csv_dir.empty()) {
        std::filesystem::create_directories(csv_dir);
        replay::writeMonteCarloCurves(csv_dir, m.result);
      }
      if (!plot_dir.empty())
        return app::runPlotScript(app::toolsDir(), {"montecarlo", "--curves", csv_dir, "--runs",
                                                    std::to_string(m.result.runs), "--out",
                                                    plot_dir, "--title", m.title});
      return app::kExitOk;
    }

    if (!json_path.empty() || !csv_dir.empty() || !plot_dir.empty())
      throw app::UsageError("--json, --csv-dir and --plot go with --merge");
    if (format != "markdown" && format != "csv" && format != "latex" && format != "json")
      throw app::UsageError("--format must be markdown, csv, latex or json");
    std::vector<std::pair<std::string, nlohmann::json>> results;
    for (const std::string& in : inputs) results.emplace_back(in, io::loadJsonFile(in));
    const eval::ResultTable table = eval::aggregateResults(results);
    const std::string text = format == "markdown" ? eval::formatMarkdown(table)
                             : format == "csv"    ? eval::formatCsv(table)
                             : format == "latex"  ? eval::formatLatex(table)
                                                  : eval::toJson(table).dump(2) + "\n";
    if (out_path.empty())
      std::cout << text;
    else
      io::writeFileAtomically(out_path, text);
    return app::kExitOk;
  });
}
