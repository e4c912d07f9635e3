#include "ocslam/association/jcbb.h"

#include <Eigen/Cholesky>
#include <limits>
#include <stdexcept>

#include "ocslam/core/chi_square.h"

namespace ocslam::association {

Jcbb::Jcbb(double gate_probability, int max_observations, std::int64_t max_nodes)
    : max_observations_(max_observations), max_nodes_(max_nodes) {
  if (!(gate_probability > 0 && gate_probability < 1))
    throw std::invalid_argument("JCBB: gate_probability must be in (0, 1)");
  if (max_observations < 1 || max_nodes < 1)
    throw std::invalid_argument("JCBB: the limits must be >= 1");
  const int max_dof = kMaxMeasurementDim * max_observations;
  gate_by_dof_.assign(max_dof + 1, 0.0);
  for (int dof = 1; dof <= max_dof; ++dof)
    gate_by_dof_[dof] = core::chiSquareQuantile(gate_probability, dof);
  L_.setZero(max_dof, max_dof);
  y_.setZero(max_dof);
  W_.setZero(max_dof, kMaxMeasurementDim);
  stack_.resize(max_observations);
}

MeasCov Jcbb::crossCovariance(int slot_a, int slot_b) const {
  // Cov(nu_a, nu_b) = H_a [[P_RR, P_Rb], [P_aR, P_ab]] H_b^T (the noises are independent).
  const LandmarkLinearization& a = lin_->slots[slot_a];
  const LandmarkLinearization& b = lin_->slots[slot_b];
  const auto P_ab = state_->cov().block<2, 2>(estimators::SlamState::index(slot_a),
                                              estimators::SlamState::index(slot_b));
  return a.H_R * (lin_->robot.P_RR * b.H_R.transpose() + b.P_RL * b.H_L.transpose()) +
         a.H_L * (a.P_RL.transpose() * b.H_R.transpose() + P_ab * b.H_L.transpose());
}

bool Jcbb::extendJoint(int pairs, int obs_index, int slot, double d2, double* d2_new) {
  // The joint innovation covariance of the hypothesis plus (obs, slot) is
  //   [[S_H, B], [B^T, C]] = [[L, 0], [W^T, L_c]] [[L, 0], [W^T, L_c]]^T,
  // W = L^-1 B, L_c L_c^T = C - W^T W, and its squared Mahalanobis distance grows by
  // |L_c^-1 (nu - W^T y)|^2 with y = L^-1 nu_H.
  const int m = lin_->m, rows = pairs * m;
  const LandmarkLinearization& L = lin_->slots[slot];
  const core::Observation& obs = (*frame_)[obs_index];
  const MeasVec nu = model_->difference(obs.z, L.z_hat);
  MeasCov schur = L.S + obs.R;
  MeasVec residual = nu;
  auto W = W_.topLeftCorner(rows, m);
  if (rows > 0) {
    for (int p = 0; p < pairs; ++p)
      W.middleRows(static_cast<Eigen::Index>(p) * m, m) = crossCovariance(stack_[p].second, slot);
    L_.topLeftCorner(rows, rows).triangularView<Eigen::Lower>().solveInPlace(W);
    schur.noalias() -= W.transpose() * W;
    residual.noalias() -= W.transpose() * y_.head(rows);
  }
  const Eigen::LLT<MeasCov> llt(schur);
  if (llt.info() != Eigen::Success) return false;
  const MeasVec y = llt.matrixL().solve(residual);
  if (rows > 0) L_.block(rows, 0, m, rows) = W.transpose();
  L_.block(rows, rows, m, m) = llt.matrixL().toDenseMatrix();
  y_.segment(rows, m) = y;
  *d2_new = d2 + y.squaredNorm();
  return true;
}

void Jcbb::search(int level, int pairs, double d2) {
  const int levels = static_cast<int>(order_.size());
  const int reachable = pairs + (levels - level);
  // The joint distance never decreases as pairings are added, so a branch that cannot beat the
  // best hypothesis in pairings, or tie it with a smaller distance, is cut.
  if (reachable < best_pairs_ || (reachable == best_pairs_ && d2 >= best_d2_)) return;
  if (level == levels) {
    best_pairs_ = pairs;
    best_d2_ = d2;
    best_ = hypothesis_;
    return;
  }
  const int obs = order_[level];
  for (int c = compat_begin_[level]; c < compat_begin_[level + 1]; ++c) {
    const int slot = compat_[c];
    if (slot_taken_[slot]) continue;
    if (++nodes_ > max_nodes_) {
      exhausted_ = true;
      return;
    }
    double d2_new = 0.0;
    if (!extendJoint(pairs, obs, slot, d2, &d2_new)) continue;
    if (d2_new > gate(lin_->m * (pairs + 1))) continue;
    slot_taken_[slot] = 1;
    hypothesis_[level] = slot;
    stack_[pairs] = {obs, slot};
    search(level + 1, pairs + 1, d2_new);
    slot_taken_[slot] = 0;
    hypothesis_[level] = -1;
    if (exhausted_) return;
  }
  search(level + 1, pairs, d2);  // the observation stays unpaired
}

bool Jcbb::pair(const FrameLinearization& lin, const estimators::SlamState& state,
                const core::MeasurementModel& model, const std::vector<core::Observation>& frame,
                std::vector<int>* pairing) {
  const int n_obs = static_cast<int>(frame.size());
  nodes_ = 0;
  // Observations with at least one individually compatible landmark, in frame order, and their
  // compatible slots by increasing distance (lin.compatible is sorted by distance), bucketed by
  // observation: cursor_[i] .. cursor_[i + 1] after the prefix sum.
  cursor_.assign(n_obs + 1, 0);
  for (const Pairing& p : lin.compatible) ++cursor_[p.obs + 1];
  order_.clear();
  for (int i = 0; i < n_obs; ++i)
    if (cursor_[i + 1] > 0) order_.push_back(i);
  const int levels = static_cast<int>(order_.size());
  if (levels > max_observations_) return false;
  for (int i = 0; i < n_obs; ++i) cursor_[i + 1] += cursor_[i];
  // Observations without compatible slots have empty buckets, so the level ranges are the
  // buckets of order_ and stay contiguous.
  compat_begin_.resize(levels + 1);
  for (int level = 0; level < levels; ++level) compat_begin_[level] = cursor_[order_[level]];
  compat_begin_[levels] = static_cast<int>(lin.compatible.size());
  compat_.resize(lin.compatible.size());
  for (const Pairing& p : lin.compatible) compat_[cursor_[p.obs]++] = p.target;

  lin_ = &lin;
  state_ = &state;
  model_ = &model;
  frame_ = &frame;
  hypothesis_.assign(levels, -1);
  best_.assign(levels, -1);
  best_pairs_ = 0;
  best_d2_ = std::numeric_limits<double>::infinity();
  exhausted_ = false;
  slot_taken_.assign(lin.slots.size(), 0);
  search(0, 0, 0.0);
  lin_ = nullptr;
  state_ = nullptr;
  model_ = nullptr;
  frame_ = nullptr;
  if (exhausted_) return false;
  pairing->assign(n_obs, -1);
  for (int level = 0; level < levels; ++level) (*pairing)[order_[level]] = best_[level];
  return true;
}

}  // namespace ocslam::association
