#pragma once
// Loader for the Victoria Park pose graph in the iSAM/GTSAM text format
// (shared/datasets/victoria_park_isam/SOURCE.md):
//
//   ODOMETRY i j dx dy dth  c1 c2 c3 c4 c5 c6    motion from pose i to pose j in the frame of i
//   LANDMARK i l x y        d1 d2 d3             landmark l at (x, y) in the frame of pose i
//
// The trailing numbers are the upper triangle of a symmetric matrix, row by row. The shipped
// victoria_park.txt stores covariances (NoiseFormat::Covariance, GTSAM's reading); iSAM's copy
// victoriaPark_isam_sqrtinfo.txt stores the upper-triangular square-root information R with
// Sigma^-1 = R^T R (NoiseFormat::SqrtInformation). Read each with its own format and both give
// the same problem (docs/datasets.md).
//
// The result is a Recording with motion = RelativePoseModel (o = (dx, dy, dth)) and
// measurement = CartesianModel (z = (x, y)), one step per pose in chain order. The file has no
// timestamps, so Step::t is the step index.

#include <optional>
#include <string>
#include <string_view>

#include "ocslam/core/recording.h"

namespace ocslam::io {

/// How the trailing matrix of a graph record is to be read.
enum class NoiseFormat {
  Covariance,       ///< upper triangle of the covariance Sigma
  SqrtInformation,  ///< upper-triangular R with Sigma^-1 = R^T R
};

/// "covariance" or "sqrt-information" (the CLI spelling); nullopt for anything else.
std::optional<NoiseFormat> noiseFormatFromName(std::string_view name);
const char* noiseFormatName(NoiseFormat format);

struct VictoriaGraphOptions {
  NoiseFormat noise = NoiseFormat::Covariance;
  /// Keep only the first max_poses poses of the chain (-1: all). The last kept pose still gets
  /// the control of the ODOMETRY record that leaves it; reading stops at that record.
  int max_poses = -1;
  /// Standard deviation of the start prior per axis (m, m, rad). The first pose fixes the gauge
  /// (the graph is relative, so the global frame is the first pose's frame): start = (0, 0, 0)
  /// with start_cov = start_sigma^2 I, a tiny but positive-definite prior.
  double start_sigma = 1e-5;
};

/// Loads the graph. Throws core::InputError "file:line: ..." on an unknown tag, a wrong field
/// count, a non-finite number, an ODOMETRY record that does not continue the chain (its i must be
/// the previous record's j, and j must be new), a LANDMARK record whose pose no ODOMETRY record has
/// introduced, a landmark id equal to a pose id, or a noise matrix that is not positive definite.
core::Recording loadVictoriaParkGraph(const std::string& path,
                                      const VictoriaGraphOptions& options = {});

}  // namespace ocslam::io
