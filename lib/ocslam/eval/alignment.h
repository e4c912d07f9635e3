#pragma once
// Aligning an estimate to a reference before scoring it (docs/outputs.md, "Alignment"), as
// trajectory-evaluation tools offer: SLAM fixes its frame only through the prior on the first
// pose, so an estimate can be the right shape in a rotated frame. `none` scores as the paper
// does; `se2` applies the rigid motion that best fits the estimated positions onto the
// reference's (least squares over every scored step, without scale); `first-pose` the one that
// maps the first scored estimated pose onto the reference's.
//
// The scorer applies it to the reference instead (its inverse): errors, RMSEs and NEES are the
// same as for the moved estimate with its covariance rotated, and the estimator is untouched.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "ocslam/core/pose2.h"
#include "ocslam/eval/reference.h"

namespace ocslam::eval {

enum class AlignmentMode { kNone, kSe2, kFirstPose };

/// "none", "se2", "first-pose"; throws std::invalid_argument for another name.
AlignmentMode parseAlignmentMode(const std::string& name);
const char* alignmentModeName(AlignmentMode mode);

/// A rigid motion of the plane: p -> R(theta) p + t, heading -> heading + theta.
struct Se2Transform {
  double theta = 0.0;
  Eigen::Vector2d t = Eigen::Vector2d::Zero();

  Eigen::Vector2d apply(const Eigen::Vector2d& p) const;
  core::Pose2 apply(const core::Pose2& x) const;
  Se2Transform inverse() const;
};

/// The rotation and translation minimising sum |R est_i + t - ref_i|^2 (closed form: the
/// centroids and the angle of the 2x2 cross-covariance). Needs at least two distinct points;
/// with fewer, the identity.
Se2Transform fitSe2(const std::vector<Eigen::Vector2d>& est,
                    const std::vector<Eigen::Vector2d>& ref);

/// The motion that maps the pose `est` onto `ref`.
Se2Transform fitFirstPose(const core::Pose2& est, const core::Pose2& ref);

/// The transform that aligns `trajectory` (one estimated pose per step) to `reference` over its
/// valid steps; std::nullopt for kNone or when no step is valid.
std::optional<Se2Transform> fitAlignment(AlignmentMode mode,
                                         const std::vector<core::Pose2>& trajectory,
                                         const Reference& reference);

/// The reference moved by `transform` (poses, headings, landmarks).
Reference transformed(const Reference& reference, const Se2Transform& transform);

}  // namespace ocslam::eval
