#include "ocslam/association/data_associator.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "ocslam/core/chi_square.h"

namespace ocslam::association {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// What became of a newcomer in DataAssociator::extendCandidates (newcomer_state_).
enum NewcomerState : char {
  kNewcomerFree,       ///< not fused into an existing candidate
  kNewcomerAssigned,   ///< fused into one
  kNewcomerContested,  ///< its best compatible candidate was taken by another newcomer
};

}  // namespace

DataAssociator::DataAssociator(AssociatorOptions options) : options_(options) {
  const AssociatorOptions& o = options_;
  if (!(o.gate_probability > 0 && o.gate_probability < 1))
    throw std::invalid_argument("association: gate_probability must be in (0, 1)");
  if (!(o.new_landmark_probability >= o.gate_probability && o.new_landmark_probability < 1))
    throw std::invalid_argument(
        "association: new_landmark_probability must be in [gate_probability, 1)");
  if (o.confirmations < 1) throw std::invalid_argument("association: confirmations must be >= 1");
  if (o.provisional_window < o.confirmations)
    throw std::invalid_argument("association: provisional_window must be >= confirmations");
  if (o.jcbb_max_observations < 1 || o.jcbb_max_nodes < 1)
    throw std::invalid_argument("association: JCBB limits must be >= 1");

  const int max_dof = kMaxMeasurementDim * o.jcbb_max_observations;
  gate_by_dof_.assign(max_dof + 1, 0.0);
  for (int dof = 1; dof <= max_dof; ++dof)
    gate_by_dof_[dof] = core::chiSquareQuantile(o.gate_probability, dof);
  for (int dof = 1; dof <= kMaxMeasurementDim; ++dof)
    new_threshold_[dof] = core::chiSquareQuantile(o.new_landmark_probability, dof);

  jc_L_.setZero(max_dof, max_dof);
  jc_y_.setZero(max_dof);
  jc_W_.setZero(max_dof, kMaxMeasurementDim);
  jc_stack_.resize(o.jcbb_max_observations);
}

void DataAssociator::reset() {
  counters_ = AssociatorCounters{};
  next_id_ = 0;
  frame_index_ = 0;
  candidates_.clear();
  decisions_.clear();
}

double DataAssociator::threshold(int dof) const { return gate_by_dof_[dof]; }

void DataAssociator::linearizeLandmarks(const estimators::SlamState& state,
                                        const core::MeasurementModel& model,
                                        const RobotPrediction& robot) {
  robot_ = robot;
  m_ = model.dim();
  const int landmarks = state.landmarkCount();
  lin_.resize(landmarks);
  const auto P = state.cov();
  const core::Pose2& x = robot.x;
  for (int slot = 0; slot < landmarks; ++slot) {
    LandmarkLinearization& L = lin_[slot];
    const int li = estimators::SlamState::index(slot);
    const Eigen::Vector2d p_L = state.landmark(slot);
    L.z_hat = model.predict(x, p_L);
    model.jacobians(x(2), p_L - x.head<2>(), &L.H_R, &L.H_L);
    L.P_RL.noalias() = robot.Phi * P.block<3, 2>(0, li);
    const MeasCov cross = L.H_R * L.P_RL * L.H_L.transpose();
    L.S = L.H_R * robot.P_RR * L.H_R.transpose() + cross + cross.transpose() +
          L.H_L * P.block<2, 2>(li, li) * L.H_L.transpose();
  }
}

void DataAssociator::computeDistances(const core::MeasurementModel& model,
                                      const std::vector<core::Observation>& frame) {
  const int n_obs = static_cast<int>(frame.size());
  const int landmarks = static_cast<int>(lin_.size());
  min_d2_.assign(n_obs, kInfinity);
  pairing_.assign(n_obs, -1);
  compatible_.clear();
  const double gate = threshold(m_), new_threshold = new_threshold_[m_];
  for (int i = 0; i < n_obs; ++i) {
    const core::Observation& obs = frame[i];
    for (int slot = 0; slot < landmarks; ++slot) {
      const LandmarkLinearization& L = lin_[slot];
      const MeasVec nu = model.difference(obs.z, L.z_hat);
      const MeasCov S = L.S + obs.R;
      // nu^T S^-1 nu >= nu_k^2 / S_kk for every component k (Cauchy-Schwarz): when that bound
      // already exceeds the new-landmark threshold, the exact distance is not needed.
      double bound = 0.0;
      for (int k = 0; k < m_; ++k) bound = std::max(bound, nu(k) * nu(k) / S(k, k));
      double d2 = bound;
      if (bound <= new_threshold) {
        const Eigen::LLT<MeasCov> llt(S);
        d2 = llt.info() == Eigen::Success ? llt.matrixL().solve(nu).squaredNorm() : kInfinity;
      }
      min_d2_[i] = std::min(min_d2_[i], d2);
      if (d2 <= gate) compatible_.push_back({d2, i, slot});
    }
  }
  std::sort(compatible_.begin(), compatible_.end());
}

void DataAssociator::pairNearestNeighbour(int landmarks) {
  slot_taken_.assign(landmarks, 0);
  for (const Pairing& p : compatible_) {
    if (pairing_[p.obs] >= 0 || slot_taken_[p.target]) continue;
    pairing_[p.obs] = p.target;
    slot_taken_[p.target] = 1;
  }
}

MeasCov DataAssociator::crossCovariance(int slot_a, int slot_b) const {
  // Cov(nu_a, nu_b) = H_a [[P_RR, P_Rb], [P_aR, P_ab]] H_b^T (the noises are independent).
  const LandmarkLinearization& a = lin_[slot_a];
  const LandmarkLinearization& b = lin_[slot_b];
  const auto P_ab = jc_state_->cov().block<2, 2>(estimators::SlamState::index(slot_a),
                                                 estimators::SlamState::index(slot_b));
  return a.H_R * (robot_.P_RR * b.H_R.transpose() + b.P_RL * b.H_L.transpose()) +
         a.H_L * (a.P_RL.transpose() * b.H_R.transpose() + P_ab * b.H_L.transpose());
}

bool DataAssociator::extendJoint(int pairs, int obs_index, int slot, double d2, double* d2_new) {
  // The joint innovation covariance of the hypothesis plus (obs, slot) is
  //   [[S_H, B], [B^T, C]] = [[L, 0], [W^T, L_c]] [[L, 0], [W^T, L_c]]^T,
  // W = L^-1 B, L_c L_c^T = C - W^T W, and its squared Mahalanobis distance grows by
  // |L_c^-1 (nu - W^T y)|^2 with y = L^-1 nu_H.
  const int m = m_, rows = pairs * m;
  const LandmarkLinearization& L = lin_[slot];
  const core::Observation& obs = (*jc_frame_)[obs_index];
  const MeasVec nu = jc_model_->difference(obs.z, L.z_hat);
  MeasCov schur = L.S + obs.R;
  MeasVec residual = nu;
  auto W = jc_W_.topLeftCorner(rows, m);
  if (rows > 0) {
    for (int p = 0; p < pairs; ++p)
      W.middleRows(p * m, m) = crossCovariance(jc_stack_[p].second, slot);
    jc_L_.topLeftCorner(rows, rows).triangularView<Eigen::Lower>().solveInPlace(W);
    schur.noalias() -= W.transpose() * W;
    residual.noalias() -= W.transpose() * jc_y_.head(rows);
  }
  const Eigen::LLT<MeasCov> llt(schur);
  if (llt.info() != Eigen::Success) return false;
  const MeasVec y = llt.matrixL().solve(residual);
  if (rows > 0) jc_L_.block(rows, 0, m, rows) = W.transpose();
  jc_L_.block(rows, rows, m, m) = llt.matrixL().toDenseMatrix();
  jc_y_.segment(rows, m) = y;
  *d2_new = d2 + y.squaredNorm();
  return true;
}

void DataAssociator::searchJcbb(int level, int pairs, double d2) {
  const int levels = static_cast<int>(jc_order_.size());
  const int reachable = pairs + (levels - level);
  // The joint distance never decreases as pairings are added, so a branch that cannot beat the
  // best hypothesis in pairings, or tie it with a smaller distance, is cut.
  if (reachable < jc_best_pairs_ || (reachable == jc_best_pairs_ && d2 >= jc_best_d2_)) return;
  if (level == levels) {
    jc_best_pairs_ = pairs;
    jc_best_d2_ = d2;
    jc_best_ = jc_hypothesis_;
    return;
  }
  const int obs = jc_order_[level];
  for (int c = jc_compat_begin_[level]; c < jc_compat_begin_[level + 1]; ++c) {
    const int slot = jc_compat_[c];
    if (slot_taken_[slot]) continue;
    if (++jc_nodes_ > options_.jcbb_max_nodes) {
      jc_exhausted_ = true;
      return;
    }
    double d2_new = 0.0;
    if (!extendJoint(pairs, obs, slot, d2, &d2_new)) continue;
    if (d2_new > threshold(m_ * (pairs + 1))) continue;
    slot_taken_[slot] = 1;
    jc_hypothesis_[level] = slot;
    jc_stack_[pairs] = {obs, slot};
    searchJcbb(level + 1, pairs + 1, d2_new);
    slot_taken_[slot] = 0;
    jc_hypothesis_[level] = -1;
    if (jc_exhausted_) return;
  }
  searchJcbb(level + 1, pairs, d2);  // the observation stays unpaired
}

bool DataAssociator::pairJointCompatibility(const estimators::SlamState& state,
                                            const core::MeasurementModel& model,
                                            const std::vector<core::Observation>& frame) {
  const int n_obs = static_cast<int>(frame.size());
  // Observations with at least one individually compatible landmark, in frame order, and their
  // compatible slots by increasing distance (compatible_ is sorted by distance), bucketed by
  // observation: jc_cursor_[i] .. jc_cursor_[i + 1] after the prefix sum.
  jc_cursor_.assign(n_obs + 1, 0);
  for (const Pairing& p : compatible_) ++jc_cursor_[p.obs + 1];
  jc_order_.clear();
  for (int i = 0; i < n_obs; ++i)
    if (jc_cursor_[i + 1] > 0) jc_order_.push_back(i);
  const int levels = static_cast<int>(jc_order_.size());
  if (levels > options_.jcbb_max_observations) return false;
  for (int i = 0; i < n_obs; ++i) jc_cursor_[i + 1] += jc_cursor_[i];
  // Observations without compatible slots have empty buckets, so the level ranges are the
  // buckets of jc_order_ and stay contiguous.
  jc_compat_begin_.resize(levels + 1);
  for (int level = 0; level < levels; ++level)
    jc_compat_begin_[level] = jc_cursor_[jc_order_[level]];
  jc_compat_begin_[levels] = static_cast<int>(compatible_.size());
  jc_compat_.resize(compatible_.size());
  for (const Pairing& p : compatible_) jc_compat_[jc_cursor_[p.obs]++] = p.target;

  jc_state_ = &state;
  jc_model_ = &model;
  jc_frame_ = &frame;
  jc_hypothesis_.assign(levels, -1);
  jc_best_.assign(levels, -1);
  jc_best_pairs_ = 0;
  jc_best_d2_ = kInfinity;
  jc_nodes_ = 0;
  jc_exhausted_ = false;
  slot_taken_.assign(lin_.size(), 0);
  searchJcbb(0, 0, 0.0);
  if (jc_exhausted_) return false;
  for (int level = 0; level < levels; ++level) pairing_[jc_order_[level]] = jc_best_[level];
  return true;
}

void DataAssociator::confirm(core::Observation& obs, int index) {
  obs.landmark_id = next_id_++;
  decisions_[index] = Decision::kNewLandmark;
  ++counters_.new_landmarks;
}

void DataAssociator::expireCandidates() {
  // Candidates whose window has passed are clutter.
  const std::size_t before = candidates_.size();
  candidates_.erase(std::remove_if(candidates_.begin(), candidates_.end(),
                                   [&](const Candidate& c) {
                                     return frame_index_ - c.first_frame >=
                                            options_.provisional_window;
                                   }),
                    candidates_.end());
  counters_.clutter_dropped += static_cast<std::int64_t>(before - candidates_.size());
  for (Candidate& c : candidates_) c.seen_this_frame = false;
}

void DataAssociator::placeNewcomers(const core::Pose2& x_R, const core::MeasurementModel& model,
                                    const std::vector<core::Observation>& frame) {
  // Each newcomer's position and its measurement-noise covariance P = G_z R G_z^T, with
  // G_z = C(phi) (grad h(r))^-1 the Jacobian of the inverse model (42) in z.
  const int n_new = static_cast<int>(newcomers_.size());
  newcomer_p_.resize(n_new);
  newcomer_P_.resize(n_new);
  const Eigen::Matrix2d C = core::rotation(x_R(2));
  for (int n = 0; n < n_new; ++n) {
    const core::Observation& obs = frame[newcomers_[n]];
    const Eigen::Vector2d r = model.toRelative(obs.z);
    const Eigen::Matrix2d grad = model.jacobianRelative(r);
    const Eigen::Matrix2d G_z = C * grad.inverse();
    newcomer_p_[n] = x_R.head<2>() + C * r;
    newcomer_P_[n] = G_z * obs.R * G_z.transpose();
  }
}

bool DataAssociator::newcomerFits(int n, const Candidate& c, double* d2) const {
  const Eigen::Vector2d diff = newcomer_p_[n] - c.p;
  if (options_.candidate_max_distance > 0 && diff.norm() > options_.candidate_max_distance)
    return false;
  *d2 = diff.dot((newcomer_P_[n] + c.P).ldlt().solve(diff));
  return *d2 <= threshold(2);
}

void DataAssociator::pairNewcomersWithCandidates() {
  candidate_pairs_.clear();
  const int n_new = static_cast<int>(newcomers_.size());
  const int existing = static_cast<int>(candidates_.size());
  for (int n = 0; n < n_new; ++n)
    for (int c = 0; c < existing; ++c) {
      double d2 = 0.0;
      if (newcomerFits(n, candidates_[c], &d2)) candidate_pairs_.push_back({d2, n, c});
    }
  std::sort(candidate_pairs_.begin(), candidate_pairs_.end());
}

bool DataAssociator::extendCandidates(std::vector<core::Observation>& frame) {
  newcomer_state_.assign(newcomers_.size(), kNewcomerFree);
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
    const int index = newcomers_[p.obs];
    if (c.sightings >= options_.confirmations) {
      confirm(frame[index], index);
      c.sightings = -1;  // confirmed: removed by handleNewcomers
      any_confirmed = true;
    } else {
      decisions_[index] = Decision::kProvisional;
      ++counters_.candidate_sightings;
    }
  }
  return any_confirmed;
}

void DataAssociator::startCandidates(int existing, std::vector<core::Observation>& frame) {
  // Free newcomers start candidates, unless they are a second sighting (in this frame) of a
  // candidate that another newcomer already extended or started: those are ambiguous.
  const int n_new = static_cast<int>(newcomers_.size());
  for (int n = 0; n < n_new; ++n) {
    if (newcomer_state_[n] == kNewcomerAssigned) continue;
    const int index = newcomers_[n];
    bool duplicate = newcomer_state_[n] == kNewcomerContested;
    for (std::size_t c = existing; c < candidates_.size() && !duplicate; ++c) {
      double d2 = 0.0;
      duplicate = newcomerFits(n, candidates_[c], &d2);
    }
    if (duplicate) {
      ++counters_.ambiguous_dropped;
      continue;
    }
    ++counters_.candidates_started;
    if (options_.confirmations <= 1) {
      confirm(frame[index], index);
      continue;
    }
    Candidate c;
    c.p = newcomer_p_[n];
    c.P = newcomer_P_[n];
    c.sightings = 1;
    c.first_frame = frame_index_;
    c.seen_this_frame = true;
    candidates_.push_back(c);
    decisions_[index] = Decision::kProvisional;
  }
}

void DataAssociator::handleNewcomers(const core::Pose2& x_R, const core::MeasurementModel& model,
                                     std::vector<core::Observation>& frame) {
  expireCandidates();
  if (newcomers_.empty()) return;
  placeNewcomers(x_R, model, frame);
  const int existing = static_cast<int>(candidates_.size());
  pairNewcomersWithCandidates();
  const bool any_confirmed = extendCandidates(frame);
  startCandidates(existing, frame);
  if (any_confirmed)
    candidates_.erase(std::remove_if(candidates_.begin(), candidates_.end(),
                                     [](const Candidate& c) { return c.sightings < 0; }),
                      candidates_.end());
}

void DataAssociator::associate(const estimators::SlamState& state,
                               const core::MeasurementModel& model,
                               std::vector<core::Observation>& frame) {
  if (!model.invertible())
    throw std::invalid_argument("data association needs an invertible measurement model (" +
                                model.name() + " is not): new landmarks start from one sighting");
  RobotPrediction robot;
  robot.x = state.robot();
  robot.P_RR = state.robotCov();
  linearizeLandmarks(state, model, robot);
  const int n_obs = static_cast<int>(frame.size());
  ++counters_.frames;
  counters_.observations += n_obs;
  decisions_.assign(n_obs, Decision::kAmbiguous);
  for (core::Observation& obs : frame) obs.landmark_id = -1;
  computeDistances(model, frame);

  if (options_.method == AssociationMethod::kJointCompatibility) {
    ++counters_.jcbb_frames;
    if (!pairJointCompatibility(state, model, frame)) {
      ++counters_.nn_fallback_frames;
      std::fill(pairing_.begin(), pairing_.end(), -1);
      pairNearestNeighbour(static_cast<int>(lin_.size()));
    }
  } else {
    pairNearestNeighbour(static_cast<int>(lin_.size()));
  }

  newcomers_.clear();
  const double new_threshold = new_threshold_[m_];
  for (int i = 0; i < n_obs; ++i) {
    if (pairing_[i] >= 0) {
      frame[i].landmark_id = state.idAt(pairing_[i]);
      decisions_[i] = Decision::kMatched;
      ++counters_.matched;
    } else if (min_d2_[i] > new_threshold) {
      newcomers_.push_back(i);
    } else {
      ++counters_.ambiguous_dropped;
    }
  }
  handleNewcomers(state.robot(), model, frame);
  ++frame_index_;
}

void DataAssociator::predictIds(const estimators::SlamState& state,
                                const core::MeasurementModel& model, const RobotPrediction& robot,
                                const std::vector<core::Observation>& frame,
                                std::vector<int>* ids) {
  linearizeLandmarks(state, model, robot);
  computeDistances(model, frame);
  pairNearestNeighbour(static_cast<int>(lin_.size()));
  ids->clear();
  for (int slot : pairing_)
    if (slot >= 0) ids->push_back(state.idAt(slot));
}

}  // namespace ocslam::association
