// ocslam-table: aggregates JSON results of ocslam-replay / ocslam-montecarlo (datasets x
// estimators x runs) into one table with the mean and standard deviation over runs, as
// Markdown, CSV, LaTeX or JSON; with --merge, combines the partial results of a sharded
// Monte-Carlo study (ocslam-montecarlo --shard K/N --partial) into exactly the table, JSON and
// curves one unsharded run gives (docs/sharding.md). Options: docs/cli.md; the work:
// app/table_command.h.

#include "ocslam/app/app_main.h"
#include "ocslam/app/cli.h"
#include "ocslam/app/table_command.h"

namespace po = boost::program_options;
using namespace ocslam;

int main(int argc, char** argv) {
  return app::runMain("ocslam-table", [&]() -> int {
    app::TableCommand c;
    app::Cli cli("ocslam-table",
                 "ocslam-table: one table from many ocslam JSON results, or the merge of a "
                 "sharded Monte-Carlo study\n\n"
                 "Usage: ocslam-table RESULT.json... [--table-format md|csv|latex|json] "
                 "[--out FILE]\n"
                 "       ocslam-table --merge PARTIAL.json... [--json FILE] [-o DIR] [--plot "
                 "DIR]\n\n"
                 "Rows are dataset (replay input file name or Monte-Carlo scenario) x reference "
                 "x estimator;\ncells are the mean and sample standard deviation over the "
                 "results given.");
    cli.json(&c.json_path, "--merge: write the merged study's JSON (as ocslam-montecarlo --json)")
        .outDir(&c.out_dir,
                "--merge: write the per-step curves to this folder (as "
                "ocslam-montecarlo -o)")
        .out(&c.out_path, "write the table to this file instead of stdout")
        .positional("inputs")
        .alias("-j", "--json")
        .alias("--csv-dir", "--out-dir")
        .alias("--format", "--table-format");
    cli.add()("table-format", po::value(&c.table_format)->default_value(c.table_format),
              "md | csv | latex | json")(
        "merge", po::bool_switch(&c.merge),
        "the inputs are partial results of one sharded study: merge them")(
        "plot", po::value(&c.plot_dir)->value_name("DIR"),
        "--merge: draw the NEES/RMSE figures into DIR")(
        "inputs", po::value(&c.inputs)->value_name("FILE"), "result files");
    if (!cli.parse(argc, argv)) return app::kExitOk;
    c.table_format_given = cli.given("table-format");
    return app::runTable(c);
  });
}
