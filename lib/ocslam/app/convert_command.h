#pragma once
// ocslam-convert's work (docs/cli.md, docs/formats.md): load a recording in any input format
// and write it as a g2o graph (io/g2o.h) or as a corner log (io/corner_log.h), optionally with
// the g2o vertices at the estimates of a MAP reference (ocslam-map --out).

#include <string>

#include "ocslam/app/input.h"

namespace ocslam::app {

struct ConvertCommand {
  InputOptions input;
  std::string to;              ///< g2o | corner-log
  std::string out_path;        ///< the converted file (never the input)
  std::string reference_path;  ///< g2o only: vertices at this MAP reference's estimates
  std::string vertices = "dead-reckoning";  ///< g2o without --reference: dead-reckoning | truth
  double lateral_sigma = 1e-6;  ///< g2o: sigma of odometry directions no control noise reaches
};

/// Runs the command; returns the exit status. Throws UsageError for options that do not fit
/// the recording (corner-log output of a recording with other models, --reference with
/// corner-log), core::InputError for bad input and a reference that is not the recording's.
int runConvert(const ConvertCommand& command);

}  // namespace ocslam::app
