#pragma once
// The EKF variants' linearisation points (docs/estimators.md, the policy table; the OC-EKF's
// steps 1-5 and the initialisation rule as docs/estimators.md cites them), computed by the
// tests from the estimates alone: the estimator's state before and after each step, the
// recording's truth, and the ids of the next step's observations. Nothing here reads an
// estimator's Jacobian log or its nullspace bookkeeping, so a comparison against them is a
// check of the rules, not of the arithmetic repeated.

#include <Eigen/Core>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "ocslam/core/pose2.h"
#include "ocslam/core/recording.h"
#include "ocslam/estimators/slam_state.h"

namespace ocslam::testing {

/// Phi_R(p_start, p_end) = [[I2, J (p_end - p_start)], [0, 1]], written out.
inline Eigen::Matrix3d robotJacobianByHand(const Eigen::Vector2d& p_start,
                                           const Eigen::Vector2d& p_end) {
  const Eigen::Vector2d d = p_end - p_start;
  Eigen::Matrix3d Phi;
  Phi << 1, 0, -d.y(), 0, 1, d.x(), 0, 0, 1;
  return Phi;
}

/// A position and heading at which H is evaluated: H = A [-I2, -J dp, I2] at (phi, dp).
struct MeasurementPoint {
  double phi = 0;
  Eigen::Vector2d dp = Eigen::Vector2d::Zero();
};

class LinearizationPoints {
 public:
  /// `policy`: std-ekf, ideal-ekf, fej-ekf or oc-ekf.
  LinearizationPoints(const std::string& policy, const core::Recording& rec)
      : policy_(policy), rec_(rec) {
    if (policy != "std-ekf" && policy != "ideal-ekf" && policy != "fej-ekf" && policy != "oc-ekf")
      throw std::invalid_argument("no linearisation rule for " + policy);
    prior_ = rec.start;  // p_{R,0|-1} = the initial pose, D_{-1} = 0
  }

  /// Propagation k -> k+1 from the posterior `s` = x_{k|k} to the prior `x_next` = x_{k+1|k};
  /// `next_ids` are the ids observed at k+1. Returns the Phi_R the rule prescribes.
  Eigen::Matrix3d propagation(int k, const estimators::SlamState& s, const core::Pose2& x_next,
                              const std::vector<int>& next_ids) {
    Eigen::Vector2d p_start = s.robot().head<2>(), p_end = x_next.head<2>();
    star_landmarks_.clear();
    if (policy_ == "ideal-ekf") {
      p_start = rec_.truth.at(k).head<2>();
      p_end = rec_.truth.at(k + 1).head<2>();
    } else if (policy_ == "fej-ekf") {
      p_start = prior_.head<2>();  // p_{R,k|k-1}
    } else if (policy_ == "oc-ekf") {
      // Step 2: O = the mapped landmarks measured at k+1, each once.
      const Eigen::Vector2d p_R = s.robot().head<2>();
      std::set<int> seen;
      std::vector<std::pair<int, Eigen::Vector2d>> e;  // (id, e_i)
      Eigen::Vector2d e_sum = Eigen::Vector2d::Zero();
      for (int id : next_ids) {
        const int slot = s.slotOf(id);
        if (slot < 0 || !seen.insert(id).second) continue;
        const Eigen::Vector2d c = n_L_.at(id) - prior_.head<2>() - D_;
        e.emplace_back(id, (s.landmark(slot) - p_R) - c);
        e_sum += e.back().second;
      }
      const Eigen::Vector2d e_bar = e_sum / static_cast<double>(e.size() + 1);
      const Eigen::Vector2d p_star = p_R + e_bar;
      for (const auto& [id, e_i] : e) star_landmarks_[id] = s.landmark(s.slotOf(id)) - e_i + e_bar;
      D_ += prior_.head<2>() - p_star;  // step 5
      p_start = p_star;
    }
    prior_ = x_next;
    return robotJacobianByHand(p_start, p_end);
  }

  /// An update of landmark `id` at step k, with the state `s` before the update.
  MeasurementPoint update(int k, const estimators::SlamState& s, int id) const {
    const int slot = s.slotOf(id);
    if (policy_ == "std-ekf") return {s.robot()(2), s.landmark(slot) - s.robot().head<2>()};
    if (policy_ == "ideal-ekf") return truthPoint(k, id);
    if (policy_ == "fej-ekf") return {prior_(2), n_L_.at(id) - prior_.head<2>()};
    // OC-EKF step 4: p*_Li - p_{R,k+1|k}; a landmark outside this step's O (initialised at
    // this step) keeps C2 through its entry: n_L - n_R.
    const auto it = star_landmarks_.find(id);
    if (it != star_landmarks_.end()) return {prior_(2), it->second - prior_.head<2>()};
    return {prior_(2), n_L_.at(id) - robotEntry()};
  }

  /// An initialisation of landmark `id` at step k, with the robot pose `x_R` it was made from
  /// and the new landmark's estimate `p_L`; records the landmark's nullspace entry.
  MeasurementPoint initialization(int k, const core::Pose2& x_R, int id,
                                  const Eigen::Vector2d& p_L) {
    n_L_[id] = p_L + D_;  // C2 at the initialising step (FEJ: D = 0)
    if (policy_ == "std-ekf") return {x_R(2), p_L - x_R.head<2>()};
    if (policy_ == "ideal-ekf") return truthPoint(k, id);
    return {prior_(2), p_L - prior_.head<2>()};
  }

  /// The robot's and landmark `id`'s entries of the nullspace the rules keep (FEJ: the prior
  /// and the first estimates; OC: both shifted by D).
  Eigen::Vector2d robotEntry() const { return prior_.head<2>() + D_; }
  Eigen::Vector2d landmarkEntry(int id) const { return n_L_.at(id); }

 private:
  MeasurementPoint truthPoint(int k, int id) const {
    const core::Pose2& x = rec_.truth.at(k);
    return {x(2), rec_.truth_landmarks.at(id) - x.head<2>()};
  }

  std::string policy_;
  const core::Recording& rec_;
  core::Pose2 prior_;
  Eigen::Vector2d D_ = Eigen::Vector2d::Zero();
  std::map<int, Eigen::Vector2d> n_L_;
  std::map<int, Eigen::Vector2d> star_landmarks_;  ///< p*_Li of this step's O
};

}  // namespace ocslam::testing
