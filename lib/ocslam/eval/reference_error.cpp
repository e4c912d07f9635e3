#include "ocslam/eval/reference_error.h"

#include <cmath>
#include <stdexcept>

#include "ocslam/core/angles.h"

namespace ocslam::eval {
namespace {

struct Rmse {
  double position = 0, heading = 0, landmark = 0;
};

Rmse rmse(const core::Recording& rec, const std::vector<core::Pose2>& poses,
          const std::map<int, Eigen::Vector2d>& landmarks, const core::Se2d& T_truth_ref,
          int* n_poses, int* n_landmarks) {
  Rmse r;
  const std::size_t n = std::min(poses.size(), rec.truth.size());
  for (std::size_t k = 0; k < n; ++k) {
    const core::Pose2 x = T_truth_ref * poses[k];
    r.position += (rec.truth[k].head<2>() - x.head<2>()).squaredNorm();
    const double dh = core::wrapAngle(rec.truth[k](2) - x(2));
    r.heading += dh * dh;
  }
  int m = 0;
  for (const auto& [id, p] : landmarks) {
    const auto it = rec.truth_landmarks.find(id);
    if (it == rec.truth_landmarks.end()) continue;
    r.landmark += (it->second - T_truth_ref * p).squaredNorm();
    ++m;
  }
  *n_poses = static_cast<int>(n);
  *n_landmarks = m;
  if (n) {
    r.position = std::sqrt(r.position / n);
    r.heading = std::sqrt(r.heading / n);
  }
  if (m) r.landmark = std::sqrt(r.landmark / m);
  return r;
}

}  // namespace

ReferenceTruthError referenceTruthError(const core::Recording& recording,
                                        const std::vector<core::Pose2>& poses,
                                        const std::map<int, Eigen::Vector2d>& landmarks) {
  if (!recording.hasTruth())
    throw std::invalid_argument("the recording has no truth to measure the reference against");
  ReferenceTruthError e;
  const Rmse plain = rmse(recording, poses, landmarks, core::Se2d(), &e.poses, &e.landmarks);
  e.position_rmse_m = plain.position;
  e.heading_rmse_rad = plain.heading;
  e.landmark_rmse_m = plain.landmark;
  std::vector<Eigen::Vector2d> est, truth;
  for (std::size_t k = 0; k < std::min(poses.size(), recording.truth.size()); ++k) {
    est.push_back(poses[k].head<2>());
    truth.push_back(recording.truth[k].head<2>());
  }
  e.T_truth_ref = core::fitSe2(est, truth);
  int np = 0, nl = 0;
  const Rmse aligned = rmse(recording, poses, landmarks, e.T_truth_ref, &np, &nl);
  e.aligned_position_rmse_m = aligned.position;
  e.aligned_heading_rmse_rad = aligned.heading;
  e.aligned_landmark_rmse_m = aligned.landmark;
  return e;
}

}  // namespace ocslam::eval
