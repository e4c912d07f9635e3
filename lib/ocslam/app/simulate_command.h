#pragma once
// ocslam-simulate's work (docs/cli.md, docs/simulation.md): simulate a scenario's recording
// and write it as a corner log.

#include <cstdint>
#include <optional>
#include <string>

namespace ocslam::app {

struct SimulateCommand {
  std::string scenario;  ///< table1 | indoor
  std::uint64_t seed = 1;
  std::string out_path;
  // Unset: the scenario's own value.
  std::optional<int> loops, landmarks, known;
  std::optional<std::uint64_t> map_seed;
  std::optional<double> dt;
  bool noise = true;
};

/// Runs the command; returns the exit status. Throws UsageError for bad options.
int runSimulate(const SimulateCommand& command);

}  // namespace ocslam::app
