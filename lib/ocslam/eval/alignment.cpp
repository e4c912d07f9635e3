#include "ocslam/eval/alignment.h"

#include <cmath>
#include <stdexcept>

#include "ocslam/core/angles.h"

namespace ocslam::eval {

AlignmentMode parseAlignmentMode(const std::string& name) {
  if (name == "none") return AlignmentMode::kNone;
  if (name == "se2") return AlignmentMode::kSe2;
  if (name == "first-pose") return AlignmentMode::kFirstPose;
  throw std::invalid_argument("the alignment must be none, se2 or first-pose (found '" +
                              name.substr(0, 40) + "')");
}

const char* alignmentModeName(AlignmentMode mode) {
  switch (mode) {
    case AlignmentMode::kSe2:
      return "se2";
    case AlignmentMode::kFirstPose:
      return "first-pose";
    case AlignmentMode::kNone:
      break;
  }
  return "none";
}

core::Se2d fitFirstPose(const core::Pose2& est, const core::Pose2& ref) {
  const double theta = core::wrapAngle(ref(2) - est(2));
  const Eigen::Vector2d rotated_est = core::rotation(theta) * Eigen::Vector2d(est(0), est(1));
  return core::Se2d(theta, Eigen::Vector2d(ref(0), ref(1)) - rotated_est);
}

std::optional<core::Se2d> fitAlignment(AlignmentMode mode,
                                       const std::vector<core::Pose2>& trajectory,
                                       const Reference& reference) {
  if (mode == AlignmentMode::kNone) return std::nullopt;
  std::vector<Eigen::Vector2d> est, ref;  // positions in the estimate's and the reference's frame
  const std::size_t n = std::min(trajectory.size(), reference.poses.size());
  for (std::size_t k = 0; k < n; ++k) {
    if (!reference.validAt(k)) continue;
    if (mode == AlignmentMode::kFirstPose) {
      if (!reference.has_heading)
        throw std::invalid_argument("first-pose alignment needs a reference with headings");
      return fitFirstPose(trajectory[k], reference.poses[k]);
    }
    est.emplace_back(trajectory[k](0), trajectory[k](1));
    ref.emplace_back(reference.poses[k](0), reference.poses[k](1));
  }
  if (est.empty()) return std::nullopt;
  return core::fitSe2(est, ref);
}

Reference transformed(const Reference& reference, const core::Se2d& T_F_ref) {
  Reference r = reference;
  for (core::Pose2& p : r.poses) p = T_F_ref * p;
  for (auto& [id, l] : r.landmarks) l = T_F_ref * l;
  return r;
}

}  // namespace ocslam::eval
