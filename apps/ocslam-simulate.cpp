// ocslam-simulate: writes a simulated corner-log recording (docs/simulation.md).
// Options: docs/cli.md; the work: app/simulate_command.h.

#include <cstdint>

#include "ocslam/app/app_main.h"
#include "ocslam/app/cli.h"
#include "ocslam/app/simulate_command.h"

namespace po = boost::program_options;
using namespace ocslam;

int main(int argc, char** argv) {
  return app::runMain("ocslam-simulate", [&]() -> int {
    app::SimulateCommand c;
    app::Cli cli("ocslam-simulate",
                 "ocslam-simulate: writes a simulated recording in the corner-log 1 format\n\n"
                 "Usage: ocslam-simulate --scenario table1|indoor --out FILE [options]\n"
                 "  table1: the paper's Section VII-A / Table I circle (10 loops, 20 landmarks)\n"
                 "  indoor: shaped like Section VIII-A (11 loops of a 20 m square, 63 corners, "
                 "20 KNOWN)");
    cli.out(&c.out_path, "output corner-log file (written atomically)");
    cli.add()("scenario", po::value(&c.scenario),
              "table1 (Section VII-A circle) or indoor (Section VIII-A square)")(
        "seed", po::value(&c.seed)->default_value(c.seed), "noise seed")(
        "loops", po::value<int>()->value_name("N"), "loops (default: table1 10, indoor 11)")(
        "landmarks", po::value<int>()->value_name("M"),
        "number of landmarks (default: table1 20, indoor 63)")(
        "known", po::value<int>()->value_name("K"),
        "indoor only: number of KNOWN corners (default 20)")(
        "map-seed", po::value<std::uint64_t>()->value_name("S"),
        "seed of the landmark map (default 1)")("dt", po::value<double>()->value_name("T"),
                                                "seconds between poses (default 1)")(
        "no-noise", "exact odometry and measurements (the noise sigmas are still written)");
    cli.range("loops", app::Cli::atLeast(1))
        .range("landmarks", app::Cli::atLeast(1))
        .range("known", app::Cli::atLeast(0))
        .range("dt", app::Cli::positive());
    if (!cli.parse(argc, argv)) return app::kExitOk;
    const auto& vm = cli.values();
    if (vm.count("loops")) c.loops = vm["loops"].as<int>();
    if (vm.count("landmarks")) c.landmarks = vm["landmarks"].as<int>();
    if (vm.count("known")) c.known = vm["known"].as<int>();
    if (vm.count("map-seed")) c.map_seed = vm["map-seed"].as<std::uint64_t>();
    if (vm.count("dt")) c.dt = vm["dt"].as<double>();
    c.noise = !vm.count("no-noise");
    return app::runSimulate(c);
  });
}
