#pragma once
// Which reference a replay is scored against (docs/cli.md, ocslam-replay), in order of
// precedence:
//   1. a batch-MAP reference file (ocslam-replay --reference), if given;
//   2. GPS fixes (--gps FILE, or --gps dataset: the dataset's own), if given, and by default
//      for a Victoria Park raw dataset that carries GPS;
//   3. the recording's TRUTH, if it has one;
//   4. none: the estimators run unscored.

#include <optional>
#include <string>

#include "ocslam/eval/reference.h"
#include "ocslam/io/dataset.h"

namespace ocslam::replay {

struct ReferenceRequest {
  std::string map_path;            ///< ocslam-reference file (ocslam-map --out); empty: none
  std::string gps_path;            ///< fixes file, "dataset", or empty
  std::string landmarks = "auto";  ///< MAP only: known | all | auto (known if KNOWN lines)
  double gps_max_dt = 0.1;         ///< s: a step is scored only if a fix is this close
  double gps_max_gap = 0.5;        ///< s: interpolate only across gaps this short
  /// The recording may be the first steps of a longer one (--max-poses): a MAP reference may
  /// then have more POSE records than it has steps; otherwise it has exactly one per step.
  bool input_truncated = false;
};

/// The reference of `data` per the precedence above; std::nullopt when there is none.
/// Throws core::InputError for a MAP reference that is not the recording's: another number of
/// POSE records than the recording has steps (fewer, when input_truncated), or POSE times that
/// are not the steps' times;
/// std::invalid_argument for a bad `landmarks` value, "known" without KNOWN lines, or
/// "--gps dataset" on a dataset without GPS.
std::optional<eval::Reference> selectReference(const io::Dataset& data,
                                               const ReferenceRequest& request);

}  // namespace ocslam::replay
