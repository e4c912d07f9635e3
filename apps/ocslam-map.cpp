// ocslam-map: batch MAP estimate of a whole recording (Ceres), the reference the filters are
// scored against (the paper's Section VIII-A); writes it as an ocslam-reference file.
// Options: docs/cli.md; the work: app/map_command.h.

#include "ocslam/app/app_main.h"
#include "ocslam/app/cli.h"
#include "ocslam/app/map_command.h"

namespace po = boost::program_options;
using namespace ocslam;

int main(int argc, char** argv) {
  return app::runMain("ocslam-map", [&]() -> int {
    app::MapCommand c;
    batch::MapOptions& opt = c.map;
    app::Cli cli("ocslam-map",
                 "ocslam-map: batch MAP estimate (Ceres) of a recording with known "
                 "correspondences,\nwritten as an ocslam-reference file (docs/map.md)\n\n"
                 "Usage: ocslam-map -i FILE [--format F] [--out REF] [options]");
    cli.input(&c.input.path,
              "recording: a corner log, a Victoria Park graph, a g2o file or an MRCLAM folder")
        .format(&c.input.format, "corner-log | victoria-isam | mrclam | g2o")
        .maxPoses(&c.input.max_poses)
        .out(&c.out_path, "write the reference to this file (default: summary only)")
        .json(&c.json_path,
              "write the solve's summary and, with truth, the reference's own error as JSON")
        .alias("-o", "--out");
    cli.add()("noise", po::value(&c.input.noise)->default_value(c.input.noise),
              "victoria-isam noise matrices: covariance | sqrt-information")(
        "covariance", po::bool_switch(&opt.compute_covariance),
        "also compute and write marginal covariances (ceres::Covariance)")(
        "solver", po::value(&c.solver)->default_value(c.solver),
        "sparse-normal-cholesky | sparse-schur (landmarks eliminated first)")(
        "init", po::value(&c.init)->default_value(c.init),
        "initial guess: dead-reckoning or an estimator name (oc-ekf, std-ekf, fej-ekf, ...)")(
        "init-fallback", po::value(&c.init_fallback)->default_value(c.init_fallback),
        "guesses tried in order when the --init filter's run fails its health checks or is "
        "not finite (comma list; none: fail instead)")(
        "robust-loss", po::value(&c.robust_loss)->default_value(c.robust_loss),
        "none | huber (on the measurement factors)")(
        "robust-scale", po::value(&opt.robust_scale)->default_value(1.0, "1"),
        "scale of the robust loss, in sigmas")(
        "max-iterations", po::value(&opt.max_iterations)->default_value(opt.max_iterations),
        "Levenberg-Marquardt iteration limit")(
        "threads", po::value(&opt.num_threads)->default_value(1), "Ceres threads");
    app::addMrclamOptions(cli, &c.input);
    cli.range("robust-scale", app::Cli::positive())
        .range("max-iterations", app::Cli::atLeast(1))
        .range("threads", app::Cli::between(1, 1024));
    if (!cli.parse(argc, argv)) return app::kExitOk;
    if (c.input.path.empty()) throw app::UsageError("--input is required");
    return app::runMap(c);
  });
}
