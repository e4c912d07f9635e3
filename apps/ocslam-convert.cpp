// ocslam-convert: a recording in any input format as a g2o graph (for g2o, GTSAM, Ceres'
// pose_graph_2d and other tools) or as a corner log, and a MAP reference as a g2o graph.
// Options: docs/cli.md; the formats: docs/formats.md; the work: app/convert_command.h.

#include "ocslam/app/app_main.h"
#include "ocslam/app/cli.h"
#include "ocslam/app/convert_command.h"

namespace po = boost::program_options;
using namespace ocslam;

int main(int argc, char** argv) {
  return app::runMain("ocslam-convert", [&]() -> int {
    app::ConvertCommand c;
    app::Cli cli("ocslam-convert",
                 "ocslam-convert: write a recording as a g2o graph or a corner log "
                 "(docs/formats.md)\n\n"
                 "Usage: ocslam-convert -i FILE [--format F] --to g2o|corner-log --out FILE\n"
                 "                      [--reference REF | --vertices truth]");
    cli.input(&c.input.path,
              "recording: a corner log, a Victoria Park graph, a g2o file or an "
              "MRCLAM folder")
        .format(&c.input.format, "corner-log | victoria-isam | mrclam | g2o")
        .maxPoses(&c.input.max_poses)
        .out(&c.out_path, "the converted file (required; never the input)")
        .alias("-o", "--out");
    cli.add()("to", po::value(&c.to), "output format: g2o | corner-log (required)")(
        "reference", po::value(&c.reference_path),
        "g2o: put the vertices at this MAP reference's estimates (ocslam-map --out)")(
        "vertices", po::value(&c.vertices)->default_value(c.vertices),
        "g2o without --reference: dead-reckoning | truth")(
        "lateral-sigma", po::value(&c.lateral_sigma)->default_value(1e-6, "1e-06"),
        "g2o: sigma (m) of an odometry direction no control noise reaches (unicycle, car)")(
        "noise", po::value(&c.input.noise)->default_value(c.input.noise),
        "victoria-isam noise matrices: covariance | sqrt-information")(
        "robot", po::value(&c.input.robot)->default_value(1), "mrclam: robot 1..5");
    cli.range("robot", app::Cli::between(1, 5)).range("lateral-sigma", app::Cli::positive());
    if (!cli.parse(argc, argv)) return app::kExitOk;
    if (c.input.path.empty()) throw app::UsageError("--input is required");
    if (c.to.empty()) throw app::UsageError("--to is required (g2o or corner-log)");
    if (c.out_path.empty()) throw app::UsageError("--out is required");
    return app::runConvert(c);
  });
}
