#pragma once
// Trajectory files other tools read (docs/outputs.md):
//   TUM   "t x y z qx qy qz qw" per line (evo, the TUM RGB-D tools): the planar pose as z = 0
//         and the yaw quaternion (qx, qy, qz, qw) = (0, 0, sin(phi/2), cos(phi/2)).
//   pose2d "t x y phi" and the 3x3 covariance of (x, y, phi) row by row (9 numbers).
// Poses are replay::StepEstimate (t, x, P). Both start with one '#' comment line naming the
// columns; numbers have 17 significant digits; files are written atomically.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "ocslam/replay/replay_engine.h"

namespace ocslam::output {

/// (qz, qw) of the rotation by `phi` about z; qw >= 0 for phi in [-pi, pi].
Eigen::Vector2d yawQuaternion(double phi);
/// The yaw in (-pi, pi] of a rotation about z given as (qz, qw) (any scale, either sign).
double quaternionYaw(double qz, double qw);

void writeTum(const std::string& path, const std::vector<replay::StepEstimate>& poses);
void writePose2d(const std::string& path, const std::vector<replay::StepEstimate>& poses);

/// Reads a TUM file back (comments skipped; throws core::InputError on a bad line); yaw from the
/// quaternion, P left zero. For tests and tools.
std::vector<replay::StepEstimate> readTum(const std::string& path);

}  // namespace ocslam::output
