#pragma once
// The input of the apps that read a recording: -i/--input, --format, --max-poses and the
// format-specific --noise and --robot (docs/cli.md), loaded in one way by every app.

#include <string>

#include "ocslam/io/dataset.h"

namespace ocslam::app {

struct InputOptions {
  std::string path;
  std::string format = "auto";       ///< a dataset format name or "auto" (detected)
  std::string noise = "covariance";  ///< Victoria Park graph: covariance | sqrt-information
  int robot = 1;                     ///< MRCLAM robot
  int max_poses = -1;                ///< -1: all
  /// MRCLAM: landmark subjects taken as KNOWN from the survey ("6,9,11"; empty: none).
  std::string known_landmarks;
  /// MRCLAM: "1,1" (as recorded), "V,W" (scales of v and w) or "auto" (fitted on the other
  /// robots' Vicon, io::fitOdometryScale).
  std::string odometry_scale = "1,1";
};

/// Adds --robot, --known-landmarks and --odometry-scale (the MRCLAM input options) to `cli`.
void addMrclamOptions(class Cli& cli, InputOptions* input);

/// The format of the input (`format`, else detected from the file). Throws core::InputError
/// (unknown format name, undetectable file).
io::DatasetFormat inputFormat(const InputOptions& input);

/// Loads the input in `format`, keeping only the first max_poses poses: the loaders that can
/// stop early are told to (Victoria Park graph, MRCLAM; Victoria Park raw counts laser scans),
/// and any longer recording is then cut to max_poses steps (and TRUTH poses). Registers the
/// path for error messages. Throws std::invalid_argument for a bad --noise.
io::Dataset loadInput(const InputOptions& input, io::DatasetFormat format);

}  // namespace ocslam::app
