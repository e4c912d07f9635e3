#pragma once
// ocslam-map's work (docs/cli.md, docs/map.md): load the input, solve the batch MAP problem
// from the chosen initial guess (and its fallbacks), print the solver's summary to stdout and
// write the ocslam-reference file (--out).

#include <string>

#include "ocslam/app/input.h"
#include "ocslam/batch/map_problem.h"

namespace ocslam::app {

struct MapCommand {
  InputOptions input;
  batch::MapOptions map;
  std::string out_path;   ///< empty: the summary only
  std::string json_path;  ///< the summary and the truth error as JSON; empty: none
  std::string solver = "sparse-normal-cholesky";
  std::string init = "oc-ekf";                          ///< dead-reckoning or an estimator
  std::string init_fallback = "oc-ukf,dead-reckoning";  ///< comma list, or none
  std::string robust_loss = "none";                     ///< none | huber
};

/// Checks the options and fills command->map from them; throws UsageError.
void resolveMapOptions(MapCommand* command);

/// Runs the command; returns the exit status (kExitFailure if no usable solution).
int runMap(MapCommand command);

}  // namespace ocslam::app
