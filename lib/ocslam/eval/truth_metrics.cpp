#include "ocslam/eval/truth_metrics.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace ocslam::eval {

void poseErrors(const core::Pose2& truth, const core::Pose2& est, const Eigen::Matrix3d& P,
                double* position_sq, double* heading_sq, double* nees) {
  Eigen::Vector3d e = truth - est;
  e(2) = core::wrapAngle(e(2));
  *position_sq = e.head<2>().squaredNorm();
  *heading_sq = e(2) * e(2);
  *nees = e.dot(P.ldlt().solve(e));
}

ReferenceScorer::ReferenceScorer(const Reference& reference)
    : ref_(reference), ids_(reference.scored_landmarks) {
  if (ids_.empty())
    for (const auto& [id, p] : ref_.landmarks) ids_.push_back(id);
  const std::size_t n = ref_.poses.size();
  errors_.valid.reserve(n);
  for (auto* v :
       {&errors_.position_sq, &errors_.heading_sq, &errors_.pose_nees, &errors_.position_var,
        &errors_.heading_var, &errors_.landmark_sq, &errors_.landmark_nees})
    v->reserve(n);
  errors_.landmark_count.reserve(n);
}

void ReferenceScorer::score(int step, const estimators::SlamState& state) {
  if (step < 0 || step >= static_cast<int>(ref_.poses.size()))
    throw std::out_of_range("no reference pose for this step");
  double psq = 0, hsq = 0, nees = 0, pvar = 0, hvar = 0;
  const bool valid = ref_.validAt(step);
  if (valid) {
    const Eigen::Matrix3d P = state.robotCov();
    poseErrors(ref_.poses[step], state.robot(), P, &psq, &hsq, &nees);
    pvar = P(0, 0) + P(1, 1);
    hvar = P(2, 2);
  }
  if (!ref_.has_heading) hsq = nees = hvar = 0;
  errors_.valid.push_back(valid ? 1 : 0);
  errors_.position_sq.push_back(psq);
  errors_.heading_sq.push_back(hsq);
  errors_.pose_nees.push_back(nees);
  errors_.position_var.push_back(pvar);
  errors_.heading_var.push_back(hvar);
  double lsq = 0, lnees = 0;
  int count = 0;
  for (int id : ids_) {
    const int slot = state.slotOf(id);
    if (slot < 0) continue;
    const auto it = ref_.landmarks.find(id);
    if (it == ref_.landmarks.end()) continue;
    const Eigen::Vector2d e = it->second - state.landmark(slot);
    lsq += e.squaredNorm();
    lnees += e.dot(Eigen::Matrix2d(state.landmarkCov(slot)).ldlt().solve(e));
    ++count;
  }
  errors_.landmark_sq.push_back(count ? lsq / count : 0.0);
  errors_.landmark_nees.push_back(count ? lnees / count : 0.0);
  errors_.landmark_count.push_back(count);
}

ErrorSummary summarizeRun(const PerStepErrors& e) {
  ErrorSummary s;
  const std::size_t n = e.size();
  if (n == 0) return s;
  double p = 0, h = 0, ne = 0, l = 0, ln = 0, pv = 0, hv = 0;
  std::size_t lk = 0, pk = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (e.valid.empty() || e.valid[k]) {
      p += e.position_sq[k];
      h += e.heading_sq[k];
      ne += e.pose_nees[k];
      pv += e.position_var[k];
      hv += e.heading_var[k];
      ++pk;
    }
    if (e.landmark_count[k] > 0) {
      l += e.landmark_sq[k];
      ln += e.landmark_nees[k];
      ++lk;
    }
  }
  s.scored_steps = pk;
  if (pk) {
    s.robot_position_rmse_m = std::sqrt(p / pk);
    s.robot_heading_rmse_rad = std::sqrt(h / pk);
    s.robot_pose_nees = ne / pk;
    s.robot_position_sigma_m = std::sqrt(pv / pk);
    s.robot_heading_sigma_rad = std::sqrt(hv / pk);
  }
  s.has_landmarks = lk > 0;
  if (lk) {
    s.landmark_position_rmse_m = std::sqrt(l / lk);
    s.landmark_position_nees = ln / lk;
  }
  return s;
}

void MonteCarloAccumulator::add(const PerStepErrors& run) {
  const std::size_t n = run.size();
  if (runs_ == 0) {
    for (auto* v : {&pos_sq_, &head_sq_, &nees_, &lm_sq_, &lm_nees_, &pos_var_, &head_var_})
      v->assign(n, ExactSum());
    lm_runs_.assign(n, 0);
  } else if (n != pos_sq_.size()) {
    throw std::invalid_argument("Monte-Carlo runs must have the same number of steps");
  }
  for (char v : run.valid)
    if (!v) throw std::invalid_argument("Monte-Carlo runs need a reference pose at every step");
  if (run.position_var.size() != n || run.heading_var.size() != n)
    throw std::invalid_argument("Monte-Carlo runs need the predicted variances at every step");
  for (std::size_t k = 0; k < n; ++k) {
    pos_sq_[k].add(run.position_sq[k]);
    head_sq_[k].add(run.heading_sq[k]);
    nees_[k].add(run.pose_nees[k]);
    pos_var_[k].add(run.position_var[k]);
    head_var_[k].add(run.heading_var[k]);
    if (run.landmark_count[k] > 0) {
      lm_sq_[k].add(run.landmark_sq[k]);
      lm_nees_[k].add(run.landmark_nees[k]);
      ++lm_runs_[k];
    }
  }
  ++runs_;
}

void MonteCarloAccumulator::merge(const MonteCarloAccumulator& other) {
  if (other.runs_ == 0) return;
  if (runs_ == 0) {
    *this = other;
    return;
  }
  const std::size_t n = pos_sq_.size();
  if (other.pos_sq_.size() != n)
    throw std::invalid_argument("Monte-Carlo runs must have the same number of steps");
  for (std::size_t k = 0; k < n; ++k) {
    pos_sq_[k].add(other.pos_sq_[k]);
    head_sq_[k].add(other.head_sq_[k]);
    nees_[k].add(other.nees_[k]);
    pos_var_[k].add(other.pos_var_[k]);
    head_var_[k].add(other.head_var_[k]);
    lm_sq_[k].add(other.lm_sq_[k]);
    lm_nees_[k].add(other.lm_nees_[k]);
    lm_runs_[k] += other.lm_runs_[k];
  }
  runs_ += other.runs_;
}

MonteCarloAccumulator::Sums MonteCarloAccumulator::sums() const {
  Sums s;
  s.runs = runs_;
  s.position_sq = pos_sq_;
  s.heading_sq = head_sq_;
  s.pose_nees = nees_;
  s.landmark_sq = lm_sq_;
  s.landmark_nees = lm_nees_;
  s.position_var = pos_var_;
  s.heading_var = head_var_;
  s.landmark_runs = lm_runs_;
  return s;
}

MonteCarloAccumulator MonteCarloAccumulator::fromSums(Sums sums) {
  MonteCarloAccumulator a;
  if (sums.runs < 0) throw std::invalid_argument("Monte-Carlo sums: a negative run count");
  if (sums.runs == 0) return a;
  const std::size_t n = sums.position_sq.size();
  for (const std::vector<ExactSum>* v :
       {&sums.heading_sq, &sums.pose_nees, &sums.landmark_sq, &sums.landmark_nees,
        &sums.position_var, &sums.heading_var})
    if (v->size() != n)
      throw std::invalid_argument("Monte-Carlo sums: series of different numbers of steps");
  if (sums.landmark_runs.size() != n)
    throw std::invalid_argument("Monte-Carlo sums: series of different numbers of steps");
  for (const int c : sums.landmark_runs)
    if (c < 0 || c > sums.runs)
      throw std::invalid_argument("Monte-Carlo sums: landmark run counts outside [0, runs]");
  a.runs_ = sums.runs;
  a.pos_sq_ = std::move(sums.position_sq);
  a.head_sq_ = std::move(sums.heading_sq);
  a.nees_ = std::move(sums.pose_nees);
  a.lm_sq_ = std::move(sums.landmark_sq);
  a.lm_nees_ = std::move(sums.landmark_nees);
  a.pos_var_ = std::move(sums.position_var);
  a.head_var_ = std::move(sums.heading_var);
  a.lm_runs_ = std::move(sums.landmark_runs);
  return a;
}

std::vector<double> MonteCarloAccumulator::positionRmse() const {
  std::vector<double> out(pos_sq_.size());
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = std::sqrt(pos_sq_[k].value() / runs_);
  return out;
}
std::vector<double> MonteCarloAccumulator::headingRmse() const {
  std::vector<double> out(head_sq_.size());
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = std::sqrt(head_sq_[k].value() / runs_);
  return out;
}
std::vector<double> MonteCarloAccumulator::positionSigma() const {
  std::vector<double> out(pos_var_.size());
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = std::sqrt(pos_var_[k].value() / runs_);
  return out;
}
std::vector<double> MonteCarloAccumulator::headingSigma() const {
  std::vector<double> out(head_var_.size());
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = std::sqrt(head_var_[k].value() / runs_);
  return out;
}
std::vector<double> MonteCarloAccumulator::poseNees() const {
  std::vector<double> out(nees_.size());
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = nees_[k].value() / runs_;
  return out;
}
std::vector<double> MonteCarloAccumulator::landmarkRmse() const {
  std::vector<double> out(lm_sq_.size(), 0.0);
  for (std::size_t k = 0; k < out.size(); ++k)
    if (lm_runs_[k] > 0) out[k] = std::sqrt(lm_sq_[k].value() / lm_runs_[k]);
  return out;
}
std::vector<double> MonteCarloAccumulator::landmarkNees() const {
  std::vector<double> out(lm_nees_.size(), 0.0);
  for (std::size_t k = 0; k < out.size(); ++k)
    if (lm_runs_[k] > 0) out[k] = lm_nees_[k].value() / lm_runs_[k];
  return out;
}

ErrorSummary MonteCarloAccumulator::summary() const {
  ErrorSummary s;
  const std::size_t n = pos_sq_.size();
  if (runs_ == 0 || n == 0) return s;
  const auto pr = positionRmse(), hr = headingRmse(), ne = poseNees(), lr = landmarkRmse(),
             ln = landmarkNees(), ps = positionSigma(), hs = headingSigma();
  double p = 0, h = 0, e = 0, l = 0, lnn = 0, psum = 0, hsum = 0;
  std::size_t lk = 0;
  for (std::size_t k = 0; k < n; ++k) {
    p += pr[k];
    h += hr[k];
    e += ne[k];
    psum += ps[k];
    hsum += hs[k];
    if (lm_runs_[k] > 0) {
      l += lr[k];
      lnn += ln[k];
      ++lk;
    }
  }
  s.scored_steps = n;
  s.robot_position_rmse_m = p / n;
  s.robot_heading_rmse_rad = h / n;
  s.robot_pose_nees = e / n;
  s.robot_position_sigma_m = psum / n;
  s.robot_heading_sigma_rad = hsum / n;
  s.has_landmarks = lk > 0;
  if (lk) {
    s.landmark_position_rmse_m = l / lk;
    s.landmark_position_nees = lnn / lk;
  }
  return s;
}

}  // namespace ocslam::eval
