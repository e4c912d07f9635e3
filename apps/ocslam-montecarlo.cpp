// ocslam-montecarlo: the paper's Monte-Carlo simulations (Tables I and II): M runs of a simulated
// scenario, every estimator on the same data of each run, multi-threaded and deterministic for
// a seed whatever the thread count.

#include <spdlog/spdlog.h>

#include <boost/program_options.hpp>
#include <filesystem>
#include <iostream>
#include <thread>

#include "ocslam/app/app_main.h"
#include "ocslam/app/options.h"
#include "ocslam/app/plot.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/eval/report.h"
#include "ocslam/io/atomic_file.h"
#include "ocslam/replay/monte_carlo.h"
#include "ocslam/replay/monte_carlo_partial.h"
#include "ocslam/replay/monte_carlo_report.h"
#include "ocslam/sim/simulator.h"

namespace po = boost::program_options;
using namespace ocslam;

int main(int argc, char** argv) {
  return app::runMain("ocslam-montecarlo", [&]() -> int {
    std::string scenario, filters, json_path, csv_dir, shard_text, partial_path, plot_dir;
    replay::MonteCarloOptions mc;
    int loops = -1;
    std::uint64_t map_seed = 1;
    po::options_description desc(
        "ocslam-montecarlo: Monte-Carlo study of the SLAM estimators on a simulated scenario\n\n"
        "Usage: ocslam-montecarlo --scenario table1 --runs M --seed S [--filters LIST]\n"
        "                         [--json OUT] [--threads T] [--csv-dir DIR] [--plot DIR]\n"
        "                         [--shard K/N --partial OUT]   (docs/sharding.md)\n\n"
        "Options");
    desc.add_options()("help,h", "print this help")(
        "scenario", po::value(&scenario)->default_value("table1"),
        "table1 (Section VII-A: circle, 20 landmarks, range-bearing), table2 (Section VII-B: "
        "the same circle, bearing-only) or indoor (Section VIII-A shape)")(
        "runs,m", po::value(&mc.runs)->default_value(50), "number of runs")(
        "seed,s", po::value(&mc.seed)->default_value(1),
        "study seed (run i uses a seed derived "
        "from it and i)")("map-seed", po::value(&map_seed)->default_value(1),
                          "seed of the fixed landmark map")(
        "loops", po::value(&loops), "loops of the trajectory (default: the scenario's)")(
        "filters,f", po::value(&filters)->default_value("all"),
        "estimators, comma separated (ideal-ekf std-ekf fej-ekf oc-ekf std-ukf oc-ukf full-ukf "
        "isam-like) or 'all' (without isam-like, the slow smoother: name it, 'all,isam-like')")(
        "threads,t",
        po::value(&mc.threads)
            ->default_value(static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))),
        "worker threads (results do not depend on it)")("json,j", po::value(&json_path),
                                                        "write the results as JSON")(
        "csv-dir", po::value(&csv_dir),
        "write per-step curves (RMSE over runs, mean NEES), one CSV per estimator")(
        "gate", po::bool_switch(&mc.estimator.gate), "chi-square gate on innovations")(
        "health-interval",
        po::value(&mc.estimator.health_interval)->default_value(mc.estimator.health_interval),
        "full PSD test of the covariance every N steps (cheap checks every step; 0: cheap only)")(
        "shard", po::value(&shard_text),
        "K/N: run only the K-th (1-based) of N contiguous, disjoint slices of the runs "
        "(by run index; needs --partial)")(
        "partial", po::value(&partial_path),
        "write the partial result (sufficient statistics) of these runs; merge partials with "
        "ocslam-table --merge")(
        "plot", po::value(&plot_dir),
        "draw NEES/RMSE figures into DIR (tools/plot_ocslam.py; needs python3-matplotlib, "
        "else a note; writes the curves there unless --csv-dir)")("quiet,q",
                                                                  "print only the table");
    po::variables_map vm;
    if (!app::parseOptions(argc, argv, desc, &vm)) return app::kExitOk;
    if (vm.count("quiet")) spdlog::set_level(spdlog::level::warn);
    if (mc.runs < 1) throw app::UsageError("--runs must be at least 1");
    if (mc.threads < 1) throw app::UsageError("--threads must be at least 1");
    if (mc.estimator.health_interval < 0) throw app::UsageError("--health-interval must be >= 0");

    std::function<core::Recording(std::uint64_t)> simulate_run;
    std::string title;
    if (scenario == "table1") {
      sim::CircleScenario sc;
      sc.map_seed = map_seed;
      if (loops > 0) sc.loops = loops;
      simulate_run = [sc](std::uint64_t s) { return sim::simulate(sc, s); };
      title = "Range-and-bearing SLAM (Table I scenario)";
    } else if (scenario == "table2") {
      sim::CircleScenario sc = sim::table2Scenario();
      sc.map_seed = map_seed;
      if (loops > 0) sc.loops = loops;
      simulate_run = [sc](std::uint64_t s) { return sim::simulate(sc, s); };
      title = "Bearing-only SLAM (Table II scenario)";
    } else if (scenario == "indoor") {
      sim::IndoorScenario sc;
      sc.map_seed = map_seed;
      if (loops > 0) sc.loops = loops;
      simulate_run = [sc](std::uint64_t s) { return sim::simulate(sc, s); };
      title = "Indoor corridor (Section VIII-A shape)";
    } else {
      throw app::UsageError("unknown --scenario '" + scenario +
                            "' (expected table1, table2 or indoor)");
    }
    const auto names = registry::parseEstimatorList(filters, true);
    replay::Shard shard;
    if (!shard_text.empty()) {
      try {
        shard = replay::parseShard(shard_text);
      } catch (const std::invalid_argument& e) {
        throw app::UsageError(e.what());
      }
      if (partial_path.empty()) throw app::UsageError("--shard needs --partial OUT");
    }
    const int total_runs = mc.runs;
    const auto [first_run, end_run] = replay::shardRuns(total_runs, shard);
    mc.first_run = first_run;
    mc.runs = end_run - first_run;
    // Everything that determines the study's numbers: partials merge only if these are equal.
    const nlohmann::json study = {{"scenario", scenario},     {"runs", total_runs},
                                  {"seed", mc.seed},          {"map_seed", map_seed},
                                  {"loops", loops},           {"filters", names},
                                  {"gate", mc.estimator.gate}};
    if (!plot_dir.empty()) {
      std::filesystem::create_directories(plot_dir);
      if (csv_dir.empty()) csv_dir = plot_dir;
    }
    if (!csv_dir.empty()) std::filesystem::create_directories(csv_dir);
    int last_pct = -1;
    mc.progress = [&](int done, int total) {
      const int pct = 100 * done / total;
      if (pct / 10 != last_pct / 10 || done == total) {
        spdlog::info("{}/{} runs", done, total);
        last_pct = pct;
      }
    };
    spdlog::info("{}: {} runs, seed {}, {} threads, estimators: {}", scenario, mc.runs, mc.seed,
                 mc.threads, filters);
    if (!shard_text.empty())
      spdlog::info("shard {}/{}: runs {}..{} of {}", shard.index, shard.count, first_run,
                   end_run - 1, total_runs);
    const replay::MonteCarloResult result = replay::runMonteCarlo(simulate_run, names, mc);

    std::string heading =
        replay::monteCarloHeading(title, result.runs, mc.seed, result.wall_time_s);
    if (!shard_text.empty())
      heading += " [shard " + shard_text + ": runs " + std::to_string(first_run) + ".." +
                 std::to_string(end_run - 1) + " of " + std::to_string(total_runs) + "]";
    std::cout << eval::formatTable(heading, replay::monteCarloRows(result));

    if (!json_path.empty())
      io::writeFileAtomically(json_path,
                              replay::monteCarloJson(study, result, mc.threads).dump(2) + "\n");
    if (!partial_path.empty())
      io::writeFileAtomically(
          partial_path, replay::partialJson(study, title, shard, result, mc.threads).dump() + "\n");
    if (!csv_dir.empty()) replay::writeMonteCarloCurves(csv_dir, result);
    if (!plot_dir.empty())
      return app::runPlotScript(app::toolsDir(),
                                {"montecarlo", "--curves", csv_dir, "--runs",
                                 std::to_string(result.runs), "--out", plot_dir, "--title", title});
    return app::kExitOk;
  });
}
