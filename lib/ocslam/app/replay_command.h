#pragma once
// ocslam-replay's work (docs/cli.md): load the input, choose its reference
// (replay/reference_selection.h), run and score every estimator, print the table to stdout and
// write the JSON, per-step CSVs, trajectories and plots asked for (output/).

#include <string>

#include "ocslam/app/input.h"
#include "ocslam/estimators/estimator.h"
#include "ocslam/replay/reference_selection.h"

namespace ocslam::app {

struct ReplayCommand {
  InputOptions input;
  std::string filters = "all";
  replay::ReferenceRequest reference;
  estimators::EstimatorOptions estimator;
  std::string json_path, out_dir, tum_dir, plot_dir;  ///< empty: not written
  std::string align = "none";  ///< none | se2 | first-pose (eval/alignment.h)
};

/// Runs the command; returns the exit status (kExitOk, or runPlotScript's for --plot).
int runReplay(ReplayCommand command);

}  // namespace ocslam::app
