#include "ocslam/eval/alignment.h"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

#include "ocslam/core/angles.h"

namespace ocslam::eval {

AlignmentMode parseAlignmentMode(const std::string& name) {
  if (name == "none") return AlignmentMode::kNone;
  if (name == "se2") return AlignmentMode::kSe2;
  if (name == "first-pose") return AlignmentMode::kFirstPose;
  throw std::invalid_argument("--align must be none, se2 or first-pose (found '" +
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

Eigen::Vector2d Se2Transform::apply(const Eigen::Vector2d& p) const {
  return Eigen::Rotation2Dd(theta) * p + t;
}

core::Pose2 Se2Transform::apply(const core::Pose2& x) const {
  const Eigen::Vector2d p = apply(Eigen::Vector2d(x(0), x(1)));
  return core::Pose2(p(0), p(1), core::wrapAngle(x(2) + theta));
}

Se2Transform Se2Transform::inverse() const {
  Se2Transform inv;
  inv.theta = -theta;
  inv.t = -(Eigen::Rotation2Dd(-theta) * t);
  return inv;
}

Se2Transform fitSe2(const std::vector<Eigen::Vector2d>& est,
                    const std::vector<Eigen::Vector2d>& ref) {
  Se2Transform T;
  const std::size_t n = std::min(est.size(), ref.size());
  if (n < 2) return T;
  Eigen::Vector2d ce = Eigen::Vector2d::Zero(), cr = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    ce += est[i];
    cr += ref[i];
  }
  ce /= static_cast<double>(n);
  cr /= static_cast<double>(n);
  // H = sum (est - ce)(ref - cr)^T; the best angle is atan2(H01 - H10, H00 + H11).
  Eigen::Matrix2d H = Eigen::Matrix2d::Zero();
  for (std::size_t i = 0; i < n; ++i) H += (est[i] - ce) * (ref[i] - cr).transpose();
  if (H.norm() == 0.0) return T;
  T.theta = std::atan2(H(0, 1) - H(1, 0), H(0, 0) + H(1, 1));
  T.t = cr - Eigen::Rotation2Dd(T.theta) * ce;
  return T;
}

Se2Transform fitFirstPose(const core::Pose2& est, const core::Pose2& ref) {
  Se2Transform T;
  T.theta = core::wrapAngle(ref(2) - est(2));
  T.t = Eigen::Vector2d(ref(0), ref(1)) -
        Eigen::Rotation2Dd(T.theta) * Eigen::Vector2d(est(0), est(1));
  return T;
}

std::optional<Se2Transform> fitAlignment(AlignmentMode mode,
                                         const std::vector<core::Pose2>& trajectory,
                                         const Reference& reference) {
  if (mode == AlignmentMode::kNone) return std::nullopt;
  std::vector<Eigen::Vector2d> est, ref;
  const std::size_t n = std::min(trajectory.size(), reference.poses.size());
  for (std::size_t k = 0; k < n; ++k) {
    if (!reference.validAt(k)) continue;
    if (mode == AlignmentMode::kFirstPose) {
      if (!reference.has_heading)
        throw std::invalid_argument("--align first-pose needs a reference with headings");
      return fitFirstPose(trajectory[k], reference.poses[k]);
    }
    est.emplace_back(trajectory[k](0), trajectory[k](1));
    ref.emplace_back(reference.poses[k](0), reference.poses[k](1));
  }
  if (est.empty()) return std::nullopt;
  return fitSe2(est, ref);
}

Reference transformed(const Reference& reference, const Se2Transform& transform) {
  Reference r = reference;
  for (core::Pose2& p : r.poses) p = transform.apply(p);
  for (auto& [id, l] : r.landmarks) l = transform.apply(l);
  return r;
}

}  // namespace ocslam::eval
