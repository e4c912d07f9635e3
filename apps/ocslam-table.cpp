// ocslam-table: aggregates JSON results of ocslam-replay / ocslam-montecarlo (datasets x
// estimators x runs) into one table with the mean and standard deviation over runs, as
// Markdown, CSV, LaTeX or JSON; with --merge, combines the partial results of a sharded
// Monte-Carlo study (ocslam-montecarlo --shard K/N --partial) into exactly the table, JSON and
// curves one unsharded run gives (docs/sharding.md); with --compare A,B, compares two
// estimators run by run (sign test, Wilcoxon signed-rank test, Hodges-Lehmann estimate;
// docs/statistics.md). Options: docs/cli.md; the work: app/table_command.h.

#include "ocslam/app/app_main.h"
#include "ocslam/app/cli.h"
#include "ocslam/app/table_command.h"

namespace po = boost::program_options;
using namespace ocslam;

int main(int argc, char** argv) {
  return app::runMain("ocslam-table", [&]() -> int {
    app::TableCommand c;
    app::Cli cli("ocslam-table",
                 "ocslam-table: one table from many ocslam JSON results, the merge of a "
                 "sharded Monte-Carlo study, or the paired comparison of two estimators\n\n"
                 "Usage: ocslam-table RESULT.json... [--table-format md|csv|latex|json] "
                 "[--out FILE]\n"
                 "       ocslam-table --merge PARTIAL.json... [--json FILE] [-o DIR] [--plot "
                 "DIR]\n"
                 "       ocslam-table --compare A,B [--metric KEY]... [--confidence C] [--json "
                 "FILE] [--out FILE] RESULT.json...\n\n"
                 "Rows are dataset (replay input file name or Monte-Carlo scenario) x reference "
                 "x estimator;\ncells are the mean and sample standard deviation over the "
                 "results given.\n--compare pairs the runs of A and B (Monte-Carlo results: by "
                 "file and run index; replay\nresults: one pair per file) and tests d = B - A "
                 "of each metric (lower is better; docs/statistics.md).");
    cli.json(&c.json_path,
             "--merge: write the merged study's JSON (as ocslam-montecarlo --json); "
             "--compare: write the comparisons as JSON")
        .outDir(&c.out_dir,
                "--merge: write the per-step curves to this folder (as "
                "ocslam-montecarlo -o)")
        .out(&c.out_path, "write the table (or --compare's table) to this file instead of stdout")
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
        "compare", po::value(&c.compare)->value_name("A,B"),
        "compare estimator A with estimator B run by run (not with --merge)")(
        "metric", po::value(&c.metrics)->value_name("KEY")->composing(),
        "--compare: a per-run metric, lower is better (repeatable; default "
        "robot_position_rmse_m): any numeric per-run key, e.g. robot_heading_rmse_rad, "
        "robot_pose_nees, landmark_position_rmse_m, cpu_time_s, or robot_pose_nees_log_distance "
        "= |ln(NEES/3)|, landmark_position_nees_log_distance = |ln(NEES/2)|")(
        "confidence",
        po::value(&c.confidence)->default_value(c.confidence, app::defaultText(c.confidence)),
        "--compare: the level of the Hodges-Lehmann interval, in (0, 1)")(
        "inputs", po::value(&c.inputs)->value_name("FILE"), "result files");
    cli.range("confidence", app::Cli::probability());
    if (!cli.parse(argc, argv)) return app::kExitOk;
    c.table_format_given = cli.given("table-format");
    return app::runTable(c);
  });
}
