#include "ocslam/association/candidate_tracker.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>

#include "ocslam/core/chi_square.h"

namespace ocslam::association {
namespace {

/// What became of a newcomer in CandidateTracker::extend (newcomer_state_).
enum NewcomerState : char {
  kNewcomerFree,       ///< not fused into an existing candidate
  kNewcomerAssigned,   ///< fused into one
  kNewcomerContested,  ///< its best compatible candidate was taken by another newcomer
};

}  // namespace

CandidateTracker::CandidateTracker(const AssociatorOptions& options)
    : confirmations_(options.confirmations),
      provisional_window_(options.provisional_window),
      max_distance_(options.candidate_max_distance),
      gate_(core::chiSquareQuantile(options.gate_probability, 2)) {}

void CandidateTracker::reset() {
  counters_ = CandidateCounters{};
  next_id_ = 0;
  frame_index_ = 0;
  candidates_.clear();
}

void CandidateTracker::confirm(core::Observation& obs, int index,
                               std::vector<Decision>& decisions) {
  obs.landmark_id = next_id_++;
  decisions[index] = Decision::kNewLandmark;
  ++counters_.new_landmarks;
}

void CandidateTracker::expire() {
  // Candidates whose window has passed are clutter.
  const std::size_t before = candidates_.size();
  candidates_.erase(std::remove_if(candidates_.begin(), candidates_.end(),
                                   [&](const Candidate& c) {
                                     return frame_index_ - c.first_frame >= provisional_window_;
                                   }),
                    candidates_.end());
  counters_.clutter_dropped += static_cast<std::int64_t>(before - candidates_.size());
  for (Candidate& c : candidates_) c.seen_this_frame = false;
}

void CandidateTracker::place(const core::Pose2& x_R, const core::MeasurementModel& model,
                             const std::vector<core::Observation>& frame) {
  // Each newcomer's position and its measurement-noise covariance P = G_z R G_z^T, with
  // G_z = C(phi) (grad h(r))^-1 the Jacobian of the inverse model (42) in z.
  const std::vector<int>& newcomers = *newcomers_;
  const int n_new = static_cast<int>(newcomers.size());
  newcomer_p_.resize(n_new);
  newcomer_P_.resize(n_new);
  const Eigen::Matrix2d C = core::rotation(x_R(2));
  for (int n = 0; n < n_new; ++n) {
    const core::Observation& obs = frame[newcomers[n]];
    const Eigen::Vector2d r = model.toRelative(obs.z);
    const Eigen::Matrix2d grad = model.jacobianRelative(r);
    const Eigen::Matrix2d G_z = C * grad.inverse();
    newcomer_p_[n] = x_R.head<2>() + C * r;
    newcomer_P_[n] = G_z * obs.R * G_z.transpose();
  }
}

bool CandidateTracker::fits(int n, const Candidate& c, double* d2) const {
  const Eigen::Vector2d diff = newcomer_p_[n] - c.p;
  if (max_distance_ > 0 && diff.norm() > max_distance_) return false;
  *d2 = diff.dot((newcomer_P_[n] + c.P).ldlt().solve(diff));
  return *d2 <= gate_;
}

void CandidateTracker::pairWithCandidates() {
  candidate_pairs_.clear();
  const int n_new = static_cast<int>(newcomers_->size());
  const int existing = static_cast<int>(candidates_.size());
  for (int n = 0; n < n_new; ++n)
    for (int c = 0; c < existing; ++c) {
      double d2 = 0.0;
      if (fits(n, candidates_[c], &d2)) candidate_pairs_.push_back({d2, n, c});
    }
  std::sort(candidate_pairs_.begin(), candidate_pairs_.end());
}

bool CandidateTracker::extend(std::vector<core::Observation>& frame,
                              std::vector<Decision>& decisions) {
  newcomer_state_.assign(newcomers_->size(), kNewcomerFree);
  bool any_confirmed = false;
  for (const Pairing& p : candidate_pairs_) {
    Candidate& c = candidates_[p.target];
    if (newcomer_state_[p.obs] == kNewcomerAssigned) continue;
    if (c.seen_this_frame) {
      newcomer_state_[p.obs] = kNewcomerContested;
      continue;
    }
    newcomer_state_[p.obs] = kNewcomerAssigned;
    c.seen_this_frame = true;
    // Information-weighted fusion of the sighting into the candidate.
    const Eigen::Matrix2d info_c = c.P.inverse(), info_n = newcomer_P_[p.obs].inverse();
    const Eigen::Matrix2d P_fused = (info_c + info_n).inverse();
    c.p = P_fused * (info_c * c.p + info_n * newcomer_p_[p.obs]);
    c.P = 0.5 * (P_fused + P_fused.transpose());
    ++c.sightings;
    const int index = (*newcomers_)[p.obs];
    if (c.sightings >= confirmations_) {
      confirm(frame[index], index, decisions);
      c.sightings = -1;  // confirmed: removed by update()
      any_confirmed = true;
    } else {
      decisions[index] = Decision::kProvisional;
      ++counters_.candidate_sightings;
    }
  }
  return any_confirmed;
}

void CandidateTracker::start(int existing, std::vector<core::Observation>& frame,
                             std::vector<Decision>& decisions) {
  // Free newcomers start candidates, unless they are a second sighting (in this frame) of a
  // candidate that another newcomer already extended or started: those are ambiguous.
  const int n_new = static_cast<int>(newcomers_->size());
  for (int n = 0; n < n_new; ++n) {
    if (newcomer_state_[n] == kNewcomerAssigned) continue;
    const int index = (*newcomers_)[n];
    bool duplicate = newcomer_state_[n] == kNewcomerContested;
    for (std::size_t c = existing; c < candidates_.size() && !duplicate; ++c) {
      double d2 = 0.0;
      duplicate = fits(n, candidates_[c], &d2);
    }
    if (duplicate) {
      decisions[index] = Decision::kAmbiguous;
      ++counters_.duplicates_dropped;
      continue;
    }
    ++counters_.candidates_started;
    if (confirmations_ <= 1) {
      confirm(frame[index], index, decisions);
      continue;
    }
    Candidate c;
    c.p = newcomer_p_[n];
    c.P = newcomer_P_[n];
    c.sightings = 1;
    c.first_frame = frame_index_;
    c.seen_this_frame = true;
    candidates_.push_back(c);
    decisions[index] = Decision::kProvisional;
  }
}

void CandidateTracker::update(const core::Pose2& x_R, const core::MeasurementModel& model,
                              const std::vector<int>& newcomers,
                              std::vector<core::Observation>& frame,
                              std::vector<Decision>& decisions) {
  expire();
  if (!newcomers.empty()) {
    newcomers_ = &newcomers;
    place(x_R, model, frame);
    const int existing = static_cast<int>(candidates_.size());
    pairWithCandidates();
    const bool any_confirmed = extend(frame, decisions);
    start(existing, frame, decisions);
    if (any_confirmed)
      candidates_.erase(std::remove_if(candidates_.begin(), candidates_.end(),
                                       [](const Candidate& c) { return c.sightings < 0; }),
                        candidates_.end());
    newcomers_ = nullptr;
  }
  ++frame_index_;
}

}  // namespace ocslam::association
