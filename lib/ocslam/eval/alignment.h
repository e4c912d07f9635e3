#pragma once
// Aligning an estimate to a reference before scoring it (docs/outputs.md, "Alignment"), as
// trajectory-evaluation tools offer: SLAM fixes its frame only through the prior on the first
// pose, so an estimate can be the right shape in a rotated frame. `none` scores as the paper
// does; `se2` applies the rigid motion that best fits the estimated positions onto the
// reference's (least squares over every scored step, without scale); `first-pose` the one that
// maps the first scored estimated pose onto the reference's.
//
// The fit is T_ref_est (estimate-frame coordinates into the reference frame; core/se2.h). The
// scorer moves the reference into the estimate's frame instead, by T_est_ref = T_ref_est^-1:
// errors, RMSEs and NEES are the same as for the moved estimate with its covariance rotated,
// and the estimator is untouched.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "ocslam/core/pose2.h"
#include "ocslam/core/se2.h"
#include "ocslam/eval/reference.h"

namespace ocslam::eval {

enum class AlignmentMode { kNone, kSe2, kFirstPose };

/// "none", "se2", "first-pose"; throws std::invalid_argument for another name.
AlignmentMode parseAlignmentMode(const std::string& name);
const char* alignmentModeName(AlignmentMode mode);

/// T_ref_est mapping the pose `est` onto `ref`: the rotation wrap(phi_ref - phi_est), the
/// translation p_ref - R p_est.
core::Se2d fitFirstPose(const core::Pose2& est, const core::Pose2& ref);

/// T_ref_est aligning `trajectory` (one estimated pose per step) to `reference` over its valid
/// steps: kSe2 the core::fitSe2 of the estimated positions onto the reference's, kFirstPose
/// fitFirstPose at the first valid step; std::nullopt for kNone or when no step is valid.
std::optional<core::Se2d> fitAlignment(AlignmentMode mode,
                                       const std::vector<core::Pose2>& trajectory,
                                       const Reference& reference);

/// The reference expressed in another frame F: every pose (position and heading) and landmark
/// mapped by T_F_ref.
Reference transformed(const Reference& reference, const core::Se2d& T_F_ref);

}  // namespace ocslam::eval
