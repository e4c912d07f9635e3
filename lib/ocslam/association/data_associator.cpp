#include "ocslam/association/data_associator.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "ocslam/core/chi_square.h"

namespace ocslam::association {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// `o`, after checking that every option is in range (std::invalid_argument otherwise).
const AssociatorOptions& checked(const AssociatorOptions& o) {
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
  return o;
}

}  // namespace

DataAssociator::DataAssociator(AssociatorOptions options)
    : options_(checked(options)),
      jcbb_(options_.gate_probability, options_.jcbb_max_observations, options_.jcbb_max_nodes),
      tracker_(options_) {
  for (int dof = 1; dof <= kMaxMeasurementDim; ++dof) {
    gate_by_dof_[dof] = core::chiSquareQuantile(options_.gate_probability, dof);
    new_threshold_[dof] = core::chiSquareQuantile(options_.new_landmark_probability, dof);
  }
}

void DataAssociator::reset() {
  counters_ = AssociatorCounters{};
  tracker_.reset();
  decisions_.clear();
}

AssociatorCounters DataAssociator::counters() const {
  AssociatorCounters c = counters_;
  const CandidateCounters& t = tracker_.counters();
  c.new_landmarks = t.new_landmarks;
  c.candidates_started = t.candidates_started;
  c.candidate_sightings = t.candidate_sightings;
  c.clutter_dropped = t.clutter_dropped;
  c.ambiguous_dropped += t.duplicates_dropped;
  return c;
}

void DataAssociator::linearizeLandmarks(const estimators::SlamState& state,
                                        const core::MeasurementModel& model,
                                        const estimators::RobotPrediction& robot) {
  lin_.robot = robot;
  lin_.m = model.dim();
  const int landmarks = state.landmarkCount();
  lin_.slots.resize(landmarks);
  const auto P = state.cov();
  const core::Pose2& x = robot.x;
  for (int slot = 0; slot < landmarks; ++slot) {
    LandmarkLinearization& L = lin_.slots[slot];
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
  const int landmarks = static_cast<int>(lin_.slots.size());
  const int m = lin_.m;
  min_d2_.assign(n_obs, kInfinity);
  pairing_.assign(n_obs, -1);
  std::vector<Pairing>& compatible = lin_.compatible;
  compatible.clear();
  const double gate = threshold(m), new_threshold = new_threshold_[m];
  for (int i = 0; i < n_obs; ++i) {
    const core::Observation& obs = frame[i];
    for (int slot = 0; slot < landmarks; ++slot) {
      const LandmarkLinearization& L = lin_.slots[slot];
      const MeasVec nu = model.difference(obs.z, L.z_hat);
      const MeasCov S = L.S + obs.R;
      // nu^T S^-1 nu >= nu_k^2 / S_kk for every component k (Cauchy-Schwarz): when that bound
      // already exceeds the new-landmark threshold, the exact distance is not needed.
      double bound = 0.0;
      for (int k = 0; k < m; ++k) bound = std::max(bound, nu(k) * nu(k) / S(k, k));
      double d2 = bound;
      if (bound <= new_threshold) {
        const Eigen::LLT<MeasCov> llt(S);
        d2 = llt.info() == Eigen::Success ? llt.matrixL().solve(nu).squaredNorm() : kInfinity;
      }
      min_d2_[i] = std::min(min_d2_[i], d2);
      if (d2 <= gate) compatible.push_back({d2, i, slot});
    }
  }
  std::sort(compatible.begin(), compatible.end());
}

void DataAssociator::pairNearestNeighbour(int landmarks) {
  slot_taken_.assign(landmarks, 0);
  for (const Pairing& p : lin_.compatible) {
    if (pairing_[p.obs] >= 0 || slot_taken_[p.target]) continue;
    pairing_[p.obs] = p.target;
    slot_taken_[p.target] = 1;
  }
}

void DataAssociator::associate(const estimators::SlamState& state,
                               const core::MeasurementModel& model,
                               std::vector<core::Observation>& frame) {
  if (!model.invertible())
    throw std::invalid_argument("data association needs an invertible measurement model (" +
                                model.name() + " is not): new landmarks start from one sighting");
  estimators::RobotPrediction robot;  // the state's own robot: no propagation
  robot.x = state.robot();
  robot.P_RR = state.robotCov();
  linearizeLandmarks(state, model, robot);
  const int n_obs = static_cast<int>(frame.size());
  ++counters_.frames;
  counters_.observations += n_obs;
  decisions_.assign(n_obs, Decision::kAmbiguous);
  for (core::Observation& obs : frame) obs.landmark_id = -1;
  computeDistances(model, frame);

  const int landmarks = static_cast<int>(lin_.slots.size());
  if (options_.method == AssociationMethod::kJointCompatibility) {
    ++counters_.jcbb_frames;
    if (!jcbb_.pair(lin_, state, model, frame, &pairing_)) {
      ++counters_.nn_fallback_frames;
      std::fill(pairing_.begin(), pairing_.end(), -1);
      pairNearestNeighbour(landmarks);
    }
  } else {
    pairNearestNeighbour(landmarks);
  }

  newcomers_.clear();
  const double new_threshold = new_threshold_[lin_.m];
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
  tracker_.update(state.robot(), model, newcomers_, frame, decisions_);
}

void DataAssociator::predictIds(const estimators::FramePrediction& next,
                                const core::MeasurementModel& model,
                                const std::vector<core::Observation>& frame,
                                std::vector<int>* ids) {
  const estimators::SlamState& state = *next.landmarks;
  linearizeLandmarks(state, model, next.robot);
  computeDistances(model, frame);
  pairNearestNeighbour(static_cast<int>(lin_.slots.size()));
  ids->clear();
  for (int slot : pairing_)
    if (slot >= 0) ids->push_back(state.idAt(slot));
}

}  // namespace ocslam::association
