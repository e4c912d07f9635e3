// ocslam-replay: replays a recording through the listed estimators and prints a table like the
// paper's Tables I, III and IV (estimators as columns, metrics as rows, total CPU time last),
// with JSON and per-step CSV beside it. Scores against the recording's TRUTH, a batch-MAP
// reference (--reference) or GPS (--gps). Options: docs/cli.md; the work: app/replay_command.h.

#include "ocslam/app/app_main.h"
#include "ocslam/app/cli.h"
#include "ocslam/app/replay_command.h"

namespace po = boost::program_options;
using namespace ocslam;

int main(int argc, char** argv) {
  return app::runMain("ocslam-replay", [&]() -> int {
    app::ReplayCommand c;
    replay::ReferenceRequest& ref = c.reference;
    estimators::EstimatorOptions& est = c.estimator;
    app::Cli cli("ocslam-replay",
                 "ocslam-replay: replay a recording through SLAM estimators and score them\n\n"
                 "Usage: ocslam-replay -i FILE|DIR [--format F] [-f LIST] [--reference REF]\n"
                 "                     [--gps FILE] [--json FILE] [-o DIR] [--tum DIR] "
                 "[--plot DIR]");
    cli.input(&c.input.path, "recording to replay (file or dataset folder)")
        .format(&c.input.format, "corner-log | victoria-isam | victoria-raw | mrclam | g2o")
        .filters(&c.filters, "all",
                 "estimators, comma separated: ideal-ekf std-ekf fej-ekf oc-ekf std-ukf oc-ukf "
                 "full-ukf isam-like isam-1.6, or 'all' (every one the input supports except the "
                 "smoothers isam-like and isam-1.6, which run only when named: "
                 "'all,isam-like,isam-1.6'; ideal-ekf needs TRUTH lines)")
        .maxPoses(&c.input.max_poses)
        .json(&c.json_path, "write the results as JSON to this file")
        .outDir(&c.out_dir,
                "write per-step robot estimates and covariances, one CSV per estimator, and the "
                "final maps (<estimator>_landmarks.csv, reference_landmarks.csv) to this folder")
        .alias("-j", "--json");
    cli.add()("reference,r", po::value(&ref.map_path)->value_name("REF"),
              "score against this batch-MAP reference (ocslam-map --out) instead of TRUTH")(
        "gps", po::value(&ref.gps_path)->value_name("FILE"),
        "score positions against GPS fixes (t x y per line); 'dataset' uses the dataset's own "
        "GPS (Victoria Park raw, the default there when no --reference is given)")(
        "gps-max-dt",
        po::value(&ref.gps_max_dt)->default_value(ref.gps_max_dt, app::defaultText(ref.gps_max_dt)),
        "s: a step is scored only if a GPS fix is this close in time")(
        "gps-max-gap",
        po::value(&ref.gps_max_gap)
            ->default_value(ref.gps_max_gap, app::defaultText(ref.gps_max_gap)),
        "s: interpolate only between fixes at most this far apart (longer gaps are skipped)")(
        "landmarks", po::value(&ref.landmarks)->default_value(ref.landmarks),
        "landmarks scored: known (the KNOWN ones only, as the paper's Table III), unknown (the "
        "others), all, or auto (against a MAP reference: known when the recording has KNOWN "
        "landmarks; else all)")(
        "noise", po::value(&c.input.noise)->default_value(c.input.noise),
        "Victoria Park graph noise numbers: covariance (victoria_park.txt) or sqrt-information "
        "(iSAM's copy)")(
        "tum", po::value(&c.tum_dir)->value_name("DIR"),
        "write the trajectories as TUM (<estimator>.tum: t x y 0 0 0 qz qw) and 2-D "
        "(<estimator>.pose2d: t x y phi + 3x3 covariance) files, and the reference's, to DIR")(
        "plot", po::value(&c.plot_dir)->value_name("DIR"),
        "draw trajectory, error and NEES figures into DIR (tools/plot_ocslam.py; needs "
        "python3-matplotlib, else a note; writes the --out-dir files there unless given)")(
        "align", po::value(&c.align)->default_value(c.align),
        "align the estimate to the reference before scoring: none (as the paper), se2 (the "
        "rigid motion fitting the positions best) or first-pose (docs/outputs.md)")(
        "gate", po::bool_switch(&est.gate), "reject outliers by a chi-square Mahalanobis gate")(
        "gate-probability",
        po::value(&est.gate_probability)
            ->default_value(est.gate_probability, app::defaultText(est.gate_probability)),
        "probability of the gate's chi-square quantile")(
        "health-interval", po::value(&est.health_interval)->default_value(est.health_interval),
        "full PSD test of the covariance every N steps (cheap checks every step; 0: cheap only)");
    app::addMrclamOptions(cli, &c.input);
    cli.range("gps-max-dt", app::Cli::positive())
        .range("gps-max-gap", app::Cli::positive())
        .range("gate-probability", app::Cli::probability())
        .range("health-interval", app::Cli::atLeast(0));
    if (!cli.parse(argc, argv)) return app::kExitOk;
    if (c.input.path.empty()) throw app::UsageError("--input is required");
    return app::runReplay(c);
  });
}
