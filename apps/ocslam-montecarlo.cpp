// ocslam-montecarlo: the paper's Monte-Carlo simulations (Tables I and II): M runs of a simulated
// scenario, every estimator on the same data of each run, multi-threaded and deterministic for
// a seed whatever the thread count. Options: docs/cli.md; the work: app/montecarlo_command.h.

#include <algorithm>
#include <thread>

#include "ocslam/app/app_main.h"
#include "ocslam/app/cli.h"
#include "ocslam/app/montecarlo_command.h"

namespace po = boost::program_options;
using namespace ocslam;

int main(int argc, char** argv) {
  return app::runMain("ocslam-montecarlo", [&]() -> int {
    app::MonteCarloCommand c;
    replay::MonteCarloOptions& mc = c.mc;
    mc.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    app::Cli cli("ocslam-montecarlo",
                 "ocslam-montecarlo: Monte-Carlo study of the SLAM estimators on a simulated "
                 "scenario\n\n"
                 "Usage: ocslam-montecarlo --scenario table1 --runs M --seed S [-f LIST]\n"
                 "                         [--json FILE] [--threads T] [-o DIR] [--plot DIR]\n"
                 "                         [--shard K/N --partial FILE]   (docs/sharding.md)");
    cli.filters(&c.filters, "all",
                "estimators, comma separated (ideal-ekf std-ekf fej-ekf oc-ekf std-ukf oc-ukf "
                "full-ukf isam-like isam-1.6) or 'all' (without the smoothers isam-like and "
                "isam-1.6: name them, 'all,isam-like,isam-1.6')")
        .json(&c.json_path, "write the results as JSON to this file")
        .outDir(&c.out_dir,
                "write per-step curves (RMSE over runs, mean NEES), one CSV per estimator, to "
                "this folder")
        .alias("-j", "--json")
        .alias("--csv-dir", "--out-dir");
    cli.add()(
        "scenario", po::value(&c.scenario)->default_value(c.scenario),
        "table1 (Section VII-A: circle, 20 landmarks, range-bearing), table1-clear (the "
        "same with no landmark within 2.5 m of the path), table2 (Section VII-B: the same "
        "circle, bearing-only), table2-low-noise (the same with the turn-rate noise 1% of w) or "
        "indoor (Section VIII-A shape)")("runs,m", po::value(&mc.runs)->default_value(mc.runs),
                                         "number of runs")(
        "seed,s", po::value(&mc.seed)->default_value(mc.seed),
        "study seed (run i uses a seed derived from it and i)")(
        "map-seed", po::value(&c.map_seed)->default_value(c.map_seed),
        "seed of the fixed landmark map")("loops", po::value(&c.loops)->value_name("N"),
                                          "loops of the trajectory (default: the scenario's)")(
        "threads,t", po::value(&mc.threads)->default_value(mc.threads),
        "worker threads (results do not depend on it)")("gate", po::bool_switch(&mc.estimator.gate),
                                                        "chi-square gate on innovations")(
        "health-interval",
        po::value(&mc.estimator.health_interval)->default_value(mc.estimator.health_interval),
        "full PSD test of the covariance every N steps (cheap checks every step; 0: cheap only)")(
        "shard", po::value(&c.shard)->value_name("K/N"),
        "run only the K-th (1-based) of N contiguous, disjoint slices of the runs (by run "
        "index; needs --partial)")(
        "partial", po::value(&c.partial_path)->value_name("FILE"),
        "write the partial result (sufficient statistics) of these runs; merge partials with "
        "ocslam-table --merge")(
        "plot", po::value(&c.plot_dir)->value_name("DIR"),
        "draw NEES/RMSE figures into DIR (tools/plot_ocslam.py; needs python3-matplotlib, else "
        "a note; writes the curves there unless -o)");
    cli.range("runs", app::Cli::atLeast(1))
        .range("loops", app::Cli::atLeast(1))
        .range("threads", app::Cli::between(1, 1024))
        .range("health-interval", app::Cli::atLeast(0));
    if (!cli.parse(argc, argv)) return app::kExitOk;
    return app::runMonteCarloStudy(c);
  });
}
