#include "ocslam/eval/truth_metrics.h"

#include <Eigen/Cholesky>
#include <climits>
#include <cmath>
#include <cstdint>
#include <stdexcept>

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

namespace {

// A sum as [partials...] or {"partials": [...], "special": "inf" | "-inf" | "nan"}.
nlohmann::json sumToJson(const ExactSum& s) {
  nlohmann::json p = s.partials();
  if (!s.hasSpecial()) return p;
  const double v = s.special();
  return {{"partials", p}, {"special", std::isnan(v) ? "nan" : v > 0 ? "inf" : "-inf"}};
}

ExactSum sumFromJson(const nlohmann::json& j, const std::string& what) {
  const nlohmann::json* partials = &j;
  double special = 0;
  bool has_special = false;
  if (j.is_object()) {
    if (!j.contains("partials") || !j.contains("special") || !j["special"].is_string())
      throw std::invalid_argument(what + ": expected {\"partials\": [...], \"special\": ...}");
    partials = &j["partials"];
    const std::string sp = j["special"];
    if (sp == "inf")
      special = HUGE_VAL;
    else if (sp == "-inf")
      special = -HUGE_VAL;
    else if (sp == "nan")
      special = std::nan("");
    else
      throw std::invalid_argument(what + ": expected special inf, -inf or nan");
    has_special = true;
  }
  if (!partials->is_array()) throw std::invalid_argument(what + ": expected an array of numbers");
  std::vector<double> v;
  for (const auto& x : *partials) {
    if (!x.is_number()) throw std::invalid_argument(what + ": expected an array of numbers");
    const double d = x.get<double>();
    if (!std::isfinite(d)) throw std::invalid_argument(what + ": expected finite partials");
    v.push_back(d);
  }
  return ExactSum::fromParts(v, special, has_special);
}

const char* const kSumNames[] = {"position_sq",   "heading_sq",   "pose_nees",  "landmark_sq",
                                 "landmark_nees", "position_var", "heading_var"};
constexpr int kSums = 7;

}  // namespace

nlohmann::json MonteCarloAccumulator::toJson() const {
  nlohmann::json j;
  j["runs"] = runs_;
  j["steps"] = pos_sq_.size();
  const std::vector<ExactSum>* sums[] = {&pos_sq_,  &head_sq_, &nees_,    &lm_sq_,
                                         &lm_nees_, &pos_var_, &head_var_};
  for (int i = 0; i < kSums; ++i) {
    nlohmann::json a = nlohmann::json::array();
    for (const ExactSum& s : *sums[i]) a.push_back(sumToJson(s));
    j["sums"][kSumNames[i]] = std::move(a);
  }
  j["landmark_runs"] = lm_runs_;
  return j;
}

MonteCarloAccumulator MonteCarloAccumulator::fromJson(const nlohmann::json& j) {
  MonteCarloAccumulator a;
  // Counts are checked before they are narrowed to int (4294967300 must not wrap to 4).
  const auto isCount = [](const nlohmann::json& c, std::int64_t most) {
    if (c.is_number_unsigned()) return c.get<std::uint64_t>() <= static_cast<std::uint64_t>(most);
    return c.is_number_integer() && c.get<std::int64_t>() >= 0 && c.get<std::int64_t>() <= most;
  };
  if (!j.is_object() || !j.contains("runs") || !isCount(j["runs"], INT_MAX))
    throw std::invalid_argument("accumulator: expected \"runs\" (a count)");
  if (!j.contains("steps") || !j["steps"].is_number_unsigned())
    throw std::invalid_argument("accumulator: expected \"steps\" (a count)");
  a.runs_ = j["runs"];
  const std::size_t n = j["steps"];
  if (a.runs_ == 0) return a;
  std::vector<ExactSum>* sums[] = {&a.pos_sq_,  &a.head_sq_, &a.nees_,    &a.lm_sq_,
                                   &a.lm_nees_, &a.pos_var_, &a.head_var_};
  if (!j.contains("sums") || !j["sums"].is_object())
    throw std::invalid_argument("accumulator: expected \"sums\"");
  for (int i = 0; i < kSums; ++i) {
    const std::string name = std::string("sums.") + kSumNames[i];
    const auto it = j["sums"].find(kSumNames[i]);
    if (it == j["sums"].end() || !it->is_array() || it->size() != n)
      throw std::invalid_argument(name + ": expected an array of " + std::to_string(n) + " sums");
    for (std::size_t k = 0; k < n; ++k) {
      const std::string where = name + "[" + std::to_string(k) + "]";
      sums[i]->push_back(sumFromJson((*it)[k], where));
      // Sums of squares and of NEES: a negative or non-finite one is not a study's.
      const double v = sums[i]->back().value();
      if (!(std::isfinite(v) && v >= 0.0))
        throw std::invalid_argument(where +
                                    ": expected a finite, non-negative sum (of squares "
                                    "or NEES values)");
    }
  }
  if (!j.contains("landmark_runs") || !j["landmark_runs"].is_array() ||
      j["landmark_runs"].size() != n)
    throw std::invalid_argument("landmark_runs: expected an array of " + std::to_string(n) +
                                " counts");
  for (const auto& c : j["landmark_runs"]) {
    if (!isCount(c, a.runs_))
      throw std::invalid_argument("landmark_runs: expected counts between 0 and runs");
    a.lm_runs_.push_back(c.get<int>());
  }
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
