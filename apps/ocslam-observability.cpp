// ocslam-observability: builds the observability matrix (54) from each estimator's own
// Jacobians (analytic or inferred) over a run and prints, at chosen steps, the dimension of its
// numerical nullspace, the singular values that decide it and, when the recording has TRUTH,
// the largest principal angle between that nullspace and the true one (span of N at the true
// state, docs/oc-ekf.md). Results also as CSV and JSON (docs/observability.md); the plot is
// tools/plot_observability.py. Options: docs/cli.md; the work: app/observability_command.h.

#include "ocslam/app/app_main.h"
#include "ocslam/app/cli.h"
#include "ocslam/app/observability_command.h"

namespace po = boost::program_options;
using namespace ocslam;

int main(int argc, char** argv) {
  return app::runMain("ocslam-observability", [&]() -> int {
    app::ObservabilityCommand c;
    app::Cli cli("ocslam-observability",
                 "ocslam-observability: nullspace of each estimator's observability matrix (54)\n\n"
                 "Usage: ocslam-observability -i FILE [-f LIST] [--steps LIST | --every K]\n"
                 "                            [--out CSV] [--json FILE]");
    cli.input(&c.input.path, "recording (file or dataset folder)")
        .format(&c.input.format, "corner-log | victoria-isam | mrclam | g2o")
        .filters(&c.filters, c.filters,
                 "estimators (full-ukf and isam-like log no Jacobians and are skipped)")
        .maxPoses(&c.input.max_poses)
        .json(&c.json_path, "write the same (and the six smallest) as JSON")
        .out(&c.csv_path,
             "write step,estimator,nullspace_dim,the four smallest relative singular values,"
             "angle_to_true_rad,weakest3_angle_to_true_rad as CSV")
        .alias("--csv", "--out");
    cli.add()("steps", po::value(&c.steps)->value_name("LIST"),
              "report at these steps (comma-separated pose indices)")(
        "every", po::value(&c.every)->default_value(0),
        "also report at every K-th step (0: only the last step)")(
        "tolerance",
        po::value(&c.tolerance)->default_value(c.tolerance, app::defaultText(c.tolerance)),
        "singular values below tolerance x the largest count as zero");
    app::addMrclamOptions(cli, &c.input);
    cli.range("every", app::Cli::atLeast(0))
        .range("tolerance", {0, 1, true, true, "strictly between 0 and 1"});
    if (!cli.parse(argc, argv)) return app::kExitOk;
    if (c.input.path.empty()) throw app::UsageError("--input is required");
    return app::runObservability(c);
  });
}
