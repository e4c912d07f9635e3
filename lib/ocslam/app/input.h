#pragma once
// The input of the apps that read a recording: -i/--input, --format, --max-poses and the
// format-specific --noise and --robot (docs/cli.md), loaded in one way by every app.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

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
  /// MRCLAM: "fixed" (MrclamOptions' defaults) or "auto" (fitted on the other robots' Vicon,
  /// io::fitMrclamNoise; the defaults when no other robot has Vicon).
  std::string mrclam_noise = "fixed";
};

/// The MRCLAM calibration loadInput applied (docs/datasets.md), for the apps' logs and JSON.
struct MrclamSettings {
  bool applied = false;  ///< the input was MRCLAM
  int robot = 0;
  double v_scale = 1.0, w_scale = 1.0;
  std::string odometry_scale_source = "given";  ///< "leave-one-out" (auto) or "given" (V,W)
  io::OdometryScale odometry_scale_fit;         ///< with "leave-one-out": the fit
  /// The noise used: the fit with "leave-one-out", else MrclamOptions' defaults (robots empty).
  io::MrclamNoise noise;
  std::string noise_source = "fixed";  ///< "leave-one-out" or "fixed"
};

/// Adds "mrclam_odometry_scale" and "mrclam_noise" objects (docs/datasets.md, "MRCLAM noise
/// calibration") to the JSON object `root` when `settings.applied`; otherwise leaves it as is.
void addMrclamSettingsJson(const MrclamSettings& settings, nlohmann::json* root);

/// Adds --robot, --known-landmarks, --odometry-scale and --mrclam-noise (the MRCLAM input
/// options) to `cli`.
void addMrclamOptions(class Cli& cli, InputOptions* input);

/// The format of the input (`format`, else detected from the file). Throws core::InputError
/// (unknown format name, undetectable file).
io::DatasetFormat inputFormat(const InputOptions& input);

/// Loads the input in `format`, keeping only the first max_poses poses: the loaders that can
/// stop early are told to (Victoria Park graph, MRCLAM; Victoria Park raw counts laser scans),
/// and any longer recording is then cut to max_poses steps (and TRUTH poses). Registers the
/// path for error messages. Throws std::invalid_argument for a bad --noise. For MRCLAM inputs,
/// fills `mrclam` (if given) with the odometry scale and noise applied, and logs them.
io::Dataset loadInput(const InputOptions& input, io::DatasetFormat format,
                      MrclamSettings* mrclam = nullptr);

}  // namespace ocslam::app
