#pragma once
// Reference: what estimates are scored against. One type for the three references of the
// paper's tables: simulation TRUTH (Tables I-II), a batch-MAP reference trajectory and map
// (Table III) and GPS positions (Table IV).

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "ocslam/core/pose2.h"
#include "ocslam/core/position_fix.h"
#include "ocslam/core/recording.h"

namespace ocslam::eval {

struct Reference {
  std::string kind;                ///< "truth", "map" or "gps"
  std::vector<core::Pose2> poses;  ///< one per recording step
  std::vector<char> valid;         ///< per step: 1 if poses[k] is a reference; empty = all
  bool has_heading = true;         ///< false for GPS: position errors only
  std::map<int, Eigen::Vector2d> landmarks;
  /// Landmarks to score (empty: every landmark in `landmarks`).
  std::vector<int> scored_landmarks;

  bool validAt(std::size_t k) const { return valid.empty() || (k < valid.size() && valid[k]); }
  std::size_t validCount() const;
};

/// The recording's own TRUTH (throws std::invalid_argument if it has none).
Reference truthReference(const core::Recording& recording);

/// Positions at the recording's step times from `fixes` (sorted by time): linear interpolation
/// between the two fixes around t when they are at most `max_gap` s apart and one of them is
/// within `max_dt` s of t; steps in longer gaps have no reference.
Reference gpsReference(const core::Recording& recording,
                       const std::vector<core::PositionFix>& fixes, double max_dt = 0.1,
                       double max_gap = 0.5);

/// A reference trajectory with one pose per step (a batch MAP solution) and its landmarks.
Reference trajectoryReference(const core::Recording& recording,
                              const std::vector<core::Pose2>& poses,
                              const std::map<int, Eigen::Vector2d>& landmarks,
                              std::vector<int> scored_landmarks = {});

}  // namespace ocslam::eval
