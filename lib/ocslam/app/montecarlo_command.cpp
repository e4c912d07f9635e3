#include "ocslam/app/montecarlo_command.h"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <iostream>

#include "ocslam/app/app_main.h"
#include "ocslam/app/plot.h"
#include "ocslam/io/atomic_file.h"
#include "ocslam/output/json_keys.h"
#include "ocslam/output/monte_carlo_files.h"
#include "ocslam/output/monte_carlo_partial.h"
#include "ocslam/output/replay_files.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/replay/monte_carlo_report.h"
#include "ocslam/sim/simulator.h"

namespace ocslam::app {

Scenario makeScenario(const std::string& name, int loops, std::uint64_t map_seed) {
  auto circle = [&](sim::CircleScenario sc, const char* title) {
    sc.map_seed = map_seed;
    if (loops > 0) sc.loops = loops;
    return Scenario{[sc](std::uint64_t s) { return sim::simulate(sc, s); }, title};
  };
  if (name == "table1")
    return circle(sim::CircleScenario{}, "Range-and-bearing SLAM (Table I scenario)");
  if (name == "table1-clear") {
    // Table I with no landmark closer than 2.5 m to the path (docs/simulation.md).
    sim::CircleScenario sc;
    sc.landmark_min_offset = 2.5;
    return circle(sc,
                  "Range-and-bearing SLAM (Table I scenario, landmarks >= 2.5 m from the path)");
  }
  if (name == "table2")
    return circle(sim::table2Scenario(), "Bearing-only SLAM (Table II scenario)");
  if (name == "table2-low-noise")  // the turn rate's noise 1% of w (docs/simulation.md)
    return circle(sim::table2LowNoiseScenario(),
                  "Bearing-only SLAM (Table II scenario, turn-rate noise 1% of w)");
  if (name == "indoor") {
    sim::IndoorScenario sc;
    sc.map_seed = map_seed;
    if (loops > 0) sc.loops = loops;
    return {[sc](std::uint64_t s) { return sim::simulate(sc, s); },
            "Indoor corridor (Section VIII-A shape)"};
  }
  throw UsageError("unknown --scenario '" + name +
                   "' (expected table1, table1-clear, table2, table2-low-noise or indoor)");
}

int runMonteCarloStudy(MonteCarloCommand c) {
  replay::MonteCarloOptions& mc = c.mc;
  if (mc.runs < 1) throw UsageError("--runs must be at least 1");
  if (mc.threads < 1) throw UsageError("--threads must be at least 1");
  if (mc.estimator.health_interval < 0) throw UsageError("--health-interval must be >= 0");
  const Scenario scenario = makeScenario(c.scenario, c.loops, c.map_seed);
  const auto names = registry::parseEstimatorList(c.filters, true);
  replay::Shard shard;
  if (!c.shard.empty()) {
    try {
      shard = replay::parseShard(c.shard);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--shard: ") + e.what());
    }
    if (c.partial_path.empty()) throw UsageError("--shard needs --partial FILE");
  }
  const int total_runs = mc.runs;
  const auto [first_run, end_run] = replay::shardRuns(total_runs, shard);
  mc.first_run = first_run;
  mc.runs = end_run - first_run;
  // Everything that determines the study's numbers: partials merge only if these are equal.
  namespace keys = output::keys;
  const nlohmann::json study = {
      {keys::kScenario, c.scenario},
      {keys::kRuns, total_runs},
      {keys::kSeed, mc.seed},
      {keys::kMapSeed, c.map_seed},
      {"loops", c.loops},
      {keys::kFilters, names},
      {"gate", mc.estimator.gate},
      {"gate_probability", mc.estimator.gate_probability},
      // The health interval decides which runs fail, so it is part of the study too.
      {"health_interval", mc.estimator.health_interval}};
  if (!c.plot_dir.empty()) {
    std::filesystem::create_directories(c.plot_dir);
    if (c.out_dir.empty()) c.out_dir = c.plot_dir;
  }
  if (!c.out_dir.empty()) std::filesystem::create_directories(c.out_dir);
  int last_pct = -1;
  mc.progress = [&](int done, int total) {
    const int pct = 100 * done / total;
    if (pct / 10 != last_pct / 10 || done == total) {
      spdlog::info("{}/{} runs", done, total);
      last_pct = pct;
    }
  };
  spdlog::info("{}: {} runs, seed {}, {} threads, estimators: {}", c.scenario, mc.runs, mc.seed,
               mc.threads, c.filters);
  if (!c.shard.empty())
    spdlog::info("shard {}/{}: runs {}..{} of {}", shard.index, shard.count, first_run, end_run - 1,
                 total_runs);
  const replay::MonteCarloResult result = replay::runMonteCarlo(scenario.simulate, names, mc);

  std::string heading =
      replay::monteCarloHeading(scenario.title, result.runs, mc.seed, result.wall_time_s);
  if (!c.shard.empty())
    heading += " [shard " + c.shard + ": runs " + std::to_string(first_run) + ".." +
               std::to_string(end_run - 1) + " of " + std::to_string(total_runs) + "]";
  std::cout << eval::formatTable(heading, replay::monteCarloRows(result));

  {
    io::OutputBatch batch;  // the JSON, the partial and the curves appear together
    if (!c.json_path.empty())
      output::writeJson(c.json_path, output::monteCarloJson(study, result, mc.threads));
    if (!c.partial_path.empty())
      output::writePartial(c.partial_path,
                           output::partialJson(study, scenario.title, shard, result, mc.threads));
    if (!c.out_dir.empty()) output::writeMonteCarloCurves(c.out_dir, result);
    logWritten(batch.commit());
  }
  if (c.plot_dir.empty()) return kExitOk;
  return runPlotScript(toolsDir(),
                       {"montecarlo", "--curves", c.out_dir, "--runs", std::to_string(result.runs),
                        "--out", c.plot_dir, "--title", scenario.title});
}

}  // namespace ocslam::app
