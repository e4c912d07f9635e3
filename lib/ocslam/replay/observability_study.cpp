#include "ocslam/replay/observability_study.h"

#include <algorithm>
#include <stdexcept>

#include "ocslam/eval/observability.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/replay/replay_engine.h"

namespace ocslam::replay {

bool estimatorLogsJacobians(const std::string& name) {
  return registry::findEstimator(name).logs_jacobians;
}

double ObservabilityRow::smallestAt(int i) const {
  // Beyond the state size: the largest, sv(0) / sv(0) = 1 (the last of `smallest`).
  const int n = static_cast<int>(smallest.size());
  return n == 0 ? 0.0 : smallest[std::max(1, std::min(i, n)) - 1];
}

std::vector<int> reportSteps(std::vector<int> steps, int every, int last) {
  for (int k : steps)
    if (k > last)
      throw std::invalid_argument("step " + std::to_string(k) + " is beyond the last (" +
                                  std::to_string(last) + ")");
  if (every > 0)
    for (int k = every; k < last; k += every) steps.push_back(k);
  if (steps.empty() || every > 0) steps.push_back(last);
  std::sort(steps.begin(), steps.end());
  steps.erase(std::unique(steps.begin(), steps.end()), steps.end());
  return steps;
}

namespace {

void studyEstimator(const core::Recording& rec, const std::string& name,
                    const std::vector<int>& steps, double tolerance,
                    std::vector<ObservabilityRow>* rows) {
  estimators::EstimatorOptions eo;
  eo.log_jacobians = true;
  auto est = registry::makeEstimator(name, eo);
  // Landmark count per step: the state size when the matrix is cut at that step.
  std::vector<int> landmarks_at(rec.steps.size(), 0);
  std::vector<Eigen::VectorXd> true_state_at(rec.steps.size());
  replay(rec, *est, [&](int k, const estimators::SlamState& s) {
    landmarks_at[k] = s.landmarkCount();
    if (!rec.hasTruth() || !std::binary_search(steps.begin(), steps.end(), k)) return;
    // M N = 0 for N at the start of the interval k_o (the first logged measurement): the true
    // robot pose at k_o and the true landmark positions.
    int k0 = 0;
    for (const auto& r : est->jacobianLog())
      if (!r.propagation) {
        k0 = r.step;
        break;
      }
    Eigen::VectorXd x(s.dim());
    x.head<3>() = rec.truth[k0];
    for (int slot = 0; slot < s.landmarkCount(); ++slot) {
      const auto it = rec.truth_landmarks.find(s.idAt(slot));
      if (it == rec.truth_landmarks.end()) return;
      x.segment<2>(estimators::SlamState::index(slot)) = it->second;
    }
    true_state_at[k] = x;
  });
  for (int k : steps) {
    const Eigen::MatrixXd M = eval::observabilityMatrix(est->jacobianLog(), landmarks_at[k], k);
    if (M.rows() == 0) continue;
    ObservabilityRow row;
    row.step = k;
    row.estimator = name;
    // Never print nan singular values (docs/reliability.md): a non-finite matrix, or one whose
    // decomposition is not finite, means the estimator diverged.
    const auto diverged = [&] {
      row.failure =
          "the observability matrix (54) is not finite at this step (the estimator's "
          "state diverged); later steps are not studied";
      rows->push_back(row);
    };
    if (!M.allFinite()) return diverged();
    const eval::NullspaceAnalysis a = eval::analyzeNullspace(M, tolerance);
    if (!a.singular_values.allFinite() || a.singular_values.size() == 0 ||
        !(a.singular_values(0) > 0.0))
      return diverged();
    const Eigen::VectorXd& sv = a.singular_values;
    const int n = static_cast<int>(sv.size());
    row.state_dim = n;
    row.nullspace_dim = a.dimension;
    for (int i = 1; i <= std::min(6, n); ++i) row.smallest.push_back(sv(n - i) / sv(0));
    row.largest_singular_value = sv(0);
    if (true_state_at[k].size() == M.cols()) {
      const Eigen::MatrixXd N = eval::trueNullspace(true_state_at[k]);
      if (a.dimension == 3) row.angle_to_true_rad = eval::subspaceAngle(a.nullspace, N);
      if (a.weakest.cols() == 3) row.weakest3_angle_to_true_rad = eval::subspaceAngle(a.weakest, N);
    }
    rows->push_back(row);
  }
}

}  // namespace

std::vector<ObservabilityRow> observabilityStudy(const core::Recording& recording,
                                                 const std::vector<std::string>& names,
                                                 const std::vector<int>& steps, double tolerance) {
  std::vector<ObservabilityRow> rows;
  for (const std::string& name : names)
    if (estimatorLogsJacobians(name)) studyEstimator(recording, name, steps, tolerance, &rows);
  return rows;
}

}  // namespace ocslam::replay
