#include "ocslam/eval/reference.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ocslam::eval {

std::size_t Reference::validCount() const {
  if (valid.empty()) return poses.size();
  return static_cast<std::size_t>(std::count(valid.begin(), valid.end(), 1));
}

Reference truthReference(const core::Recording& recording) {
  if (!recording.hasTruth()) throw std::invalid_argument(recording.source + " has no TRUTH");
  Reference r;
  r.kind = "truth";
  r.poses = recording.truth;
  r.landmarks = recording.truth_landmarks;
  return r;
}

Reference gpsReference(const core::Recording& recording,
                       const std::vector<core::PositionFix>& fixes, double max_dt, double max_gap) {
  Reference r;
  r.kind = "gps";
  r.has_heading = false;
  r.poses.assign(recording.steps.size(), core::Pose2::Zero());
  r.valid.assign(recording.steps.size(), 0);
  if (fixes.empty()) return r;
  std::size_t j = 0;  // first fix with time >= t
  for (std::size_t k = 0; k < recording.steps.size(); ++k) {
    const double t = recording.steps[k].t;
    while (j < fixes.size() && fixes[j].t < t) ++j;
    if (j < fixes.size() && fixes[j].t == t) {
      r.poses[k] << fixes[j].x, fixes[j].y, 0.0;
      r.valid[k] = 1;
      continue;
    }
    if (j == 0 || j >= fixes.size()) continue;
    const core::PositionFix& a = fixes[j - 1];
    const core::PositionFix& b = fixes[j];
    if (b.t - a.t > max_gap || std::min(t - a.t, b.t - t) > max_dt) continue;
    const double s = (t - a.t) / (b.t - a.t);
    r.poses[k] << a.x + s * (b.x - a.x), a.y + s * (b.y - a.y), 0.0;
    r.valid[k] = 1;
  }
  return r;
}

Reference trajectoryReference(const core::Recording& recording,
                              const std::vector<core::Pose2>& poses,
                              const std::map<int, Eigen::Vector2d>& landmarks,
                              std::vector<int> scored_landmarks) {
  if (poses.size() != recording.steps.size())
    throw std::invalid_argument("the reference has " + std::to_string(poses.size()) +
                                " poses but the recording " +
                                std::to_string(recording.steps.size()) + " steps");
  Reference r;
  r.kind = "map";
  r.poses = poses;
  r.landmarks = landmarks;
  r.scored_landmarks = std::move(scored_landmarks);
  return r;
}

}  // namespace ocslam::eval
