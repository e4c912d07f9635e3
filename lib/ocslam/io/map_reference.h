#pragma once
// The MAP reference file (docs/formats.md, "MAP reference"): what ocslam-map writes
// (output/map_reference_writer.h) and what filters are scored against. Its records, and their
// reader. Text, one record per line, '#' starts a comment:
//
//   FORMAT ocslam-reference 1                           first record, exactly once
//   POSE t x y phi                                      one per step, in step order (t
//                                                       non-decreasing, phi in [-pi, pi])
//   POSE_COV t c_xx c_xy c_xphi c_yy c_yphi c_phiphi    optional, right after its POSE (same t)
//   LANDMARK id x y                                     id >= 0, each id once
//   LANDMARK_COV id c_xx c_xy c_yy                      optional, right after its LANDMARK
//
// Numbers are written with 17 significant digits, so a file reads back bit-identical.

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ocslam/core/pose2.h"

namespace ocslam::io {

/// The only format line loadMapReference accepts.
inline constexpr const char* kMapReferenceFormatLine = "FORMAT ocslam-reference 1";

struct ReferencePose {
  double t = 0.0;
  core::Pose2 x = core::Pose2::Zero();
  std::optional<Eigen::Matrix3d> cov;  ///< [x, y, phi] marginal covariance, if written
  int line = 0;                        ///< its line in the file read (0: not read from a file)
};

struct ReferenceLandmark {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  std::optional<Eigen::Matrix2d> cov;
};

struct MapReference {
  std::vector<ReferencePose> poses;            ///< in step order
  std::map<int, ReferenceLandmark> landmarks;  ///< by id
};

/// Reads a reference file; throws core::InputError "file:line: expected ..." on anything the
/// format above does not allow.
MapReference loadMapReference(const std::string& path);

}  // namespace ocslam::io
