#pragma once
// ocslam-montecarlo's work (docs/cli.md): simulate the scenario's runs, run every estimator on
// each, print the table to stdout and write the JSON, partial result, curves and plots asked
// for (output/).

#include <cstdint>
#include <functional>
#include <string>

#include "ocslam/core/recording.h"
#include "ocslam/replay/monte_carlo.h"

namespace ocslam::app {

struct MonteCarloCommand {
  std::string scenario = "table1";  ///< table1 | table1-clear | table2 | table2-low-noise | indoor
  std::string filters = "all";
  replay::MonteCarloOptions mc;
  int loops = -1;  ///< -1: the scenario's
  std::uint64_t map_seed = 1;
  std::string shard;  ///< "K/N" or empty
  std::string json_path, partial_path, out_dir, plot_dir;
};

/// The run simulator and table title of a scenario; throws UsageError for an unknown one.
struct Scenario {
  std::function<core::Recording(std::uint64_t)> simulate;
  std::string title;
};
Scenario makeScenario(const std::string& name, int loops, std::uint64_t map_seed);

/// Runs the command; returns the exit status (kExitOk, or runPlotScript's for --plot).
int runMonteCarloStudy(MonteCarloCommand command);

}  // namespace ocslam::app
