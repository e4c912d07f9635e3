#pragma once
// ocslam-observability's work (docs/cli.md, docs/observability.md): the nullspace of each
// estimator's observability matrix (54) at chosen steps (replay/observability_study.h),
// printed to stdout and written as CSV (--out) and JSON (--json).

#include <string>
#include <vector>

#include "ocslam/app/input.h"

namespace ocslam::app {

struct ObservabilityCommand {
  InputOptions input;
  std::string filters = "ideal-ekf,std-ekf,fej-ekf,oc-ekf,std-ukf,oc-ukf";
  std::string steps;  ///< comma-separated step indices
  int every = 0;      ///< also every K-th step (0: only the last)
  double tolerance = 1e-9;
  std::string csv_path, json_path;
};

/// "10,50,200" -> {10, 50, 200}; throws UsageError on anything else.
std::vector<int> parseSteps(const std::string& list);

/// Runs the command; returns the exit status.
int runObservability(const ObservabilityCommand& command);

}  // namespace ocslam::app
