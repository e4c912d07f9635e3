#pragma once
// Jcbb: joint compatibility branch and bound (Neira & Tardos, IEEE T-RA 17(6), 2001) over one
// frame (docs/association.md, "Method"): of the hypotheses that pair each observation with at
// most one individually compatible landmark, and each landmark with at most one observation,
// the one with the most pairings whose joint innovation (stacked over the pairings, with the
// full cross covariance: robot-landmark and landmark-landmark blocks) passes
// chi2(m * pairings, gate_probability); ties go to the smaller joint d2.
//
// The joint covariance is factorised incrementally: adding a pairing appends one block row to
// its Cholesky factor, so a search node costs O(pairings) and the joint distance never
// decreases along a branch; a branch that cannot beat the best hypothesis (in pairings, or by
// a tie with a smaller d2) is cut. Frames with more than `max_observations` observations that
// have a compatible landmark, and searches that try more than `max_nodes` extensions, are left
// to the caller (pair() returns false). The search reuses its workspace: no allocation per
// node.

#include <Eigen/Core>
#include <cstdint>
#include <utility>
#include <vector>

#include "ocslam/association/frame_linearization.h"
#include "ocslam/core/measurement_model.h"
#include "ocslam/core/recording.h"
#include "ocslam/estimators/slam_state.h"

namespace ocslam::association {

class Jcbb {
 public:
  /// Throws std::invalid_argument for a gate_probability outside (0, 1) or limits below 1.
  Jcbb(double gate_probability, int max_observations, std::int64_t max_nodes);

  /// The best hypothesis for `frame`, linearised in `lin` against the landmarks of `state` (its
  /// covariance gives the landmark-landmark blocks): *pairing gets, per observation, the paired
  /// slot or -1. Returns false, leaving *pairing untouched, when the frame has more than
  /// max_observations observations with a compatible landmark or the search ran out of nodes.
  bool pair(const FrameLinearization& lin, const estimators::SlamState& state,
            const core::MeasurementModel& model, const std::vector<core::Observation>& frame,
            std::vector<int>* pairing);

  /// Extensions tried by the last pair().
  std::int64_t nodes() const { return nodes_; }

 private:
  void search(int level, int pairs, double d2);
  /// Extends the joint factorisation by (obs, slot) at block `pairs`; false if not positive.
  bool extendJoint(int pairs, int obs, int slot, double d2, double* d2_new);
  /// Cov(nu_a, nu_b) of the innovations of two landmarks.
  MeasCov crossCovariance(int slot_a, int slot_b) const;
  double gate(int dof) const { return gate_by_dof_[dof]; }

  int max_observations_;
  std::int64_t max_nodes_;
  std::vector<double> gate_by_dof_;  ///< chi2(dof, gate_probability), dof = 0 .. max

  // The frame being searched (valid during pair()).
  const FrameLinearization* lin_ = nullptr;
  const estimators::SlamState* state_ = nullptr;
  const core::MeasurementModel* model_ = nullptr;
  const std::vector<core::Observation>* frame_ = nullptr;

  // Workspace (reused).
  std::vector<int> order_;                  ///< observations with compatible landmarks
  std::vector<int> cursor_;                 ///< per observation: bucket bounds, then fill cursor
  std::vector<int> compat_begin_;           ///< per order_ entry, into compat_ (+ end)
  std::vector<int> compat_;                 ///< compatible slots, by increasing d2
  std::vector<char> slot_taken_;            ///< per slot: paired in the current hypothesis
  std::vector<std::pair<int, int>> stack_;  ///< (obs, slot) of the current hypothesis
  std::vector<int> hypothesis_, best_;      ///< per order_ entry: slot or -1
  int best_pairs_ = 0;
  double best_d2_ = 0.0;
  std::int64_t nodes_ = 0;
  bool exhausted_ = false;
  Eigen::MatrixXd L_;  ///< lower Cholesky factor of the joint innovation covariance
  Eigen::VectorXd y_;  ///< L^-1 nu of the joint innovation
  Eigen::MatrixXd W_;  ///< workspace: L^-1 B
};

}  // namespace ocslam::association
