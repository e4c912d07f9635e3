#include "ocslam/output/observability_files.h"

#include <cstdio>

#include "ocslam/output/json_keys.h"
#include "ocslam/output/version.h"

namespace ocslam::output {

std::string angleText(double angle, const char* none) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", angle);
  return angle >= 0 ? std::string(b) : std::string(none);
}

std::string observabilityCsv(const std::vector<replay::ObservabilityRow>& rows) {
  std::string csv =
      "step,estimator,nullspace_dim,sigma_4th_smallest,sigma_3rd_smallest,"
      "sigma_2nd_smallest,sigma_smallest,angle_to_true_rad,weakest3_angle_to_true_rad,failure\n";
  for (const replay::ObservabilityRow& r : rows) {
    char row[512];
    if (!r.failure.empty()) {  // no numbers: the estimator diverged at this step
      csv += std::to_string(r.step) + "," + r.estimator + ",,,,,,,,diverged\n";
      continue;
    }
    std::snprintf(row, sizeof row, "%d,%s,%d,%.6g,%.6g,%.6g,%.6g,%s,%s,\n", r.step,
                  r.estimator.c_str(), r.nullspace_dim, r.smallestAt(4), r.smallestAt(3),
                  r.smallestAt(2), r.smallestAt(1), angleText(r.angle_to_true_rad, "").c_str(),
                  angleText(r.weakest3_angle_to_true_rad, "").c_str());
    csv += row;
  }
  return csv;
}

nlohmann::json observabilityJson(const std::string& input, const core::Recording& recording,
                                 double tolerance,
                                 const std::vector<replay::ObservabilityRow>& rows) {
  auto angle = [](double v) { return v >= 0 ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json out = nlohmann::json::array();
  for (const replay::ObservabilityRow& r : rows) {
    nlohmann::json j;
    j[keys::kObservabilityStep] = r.step;
    j[keys::kObservabilityEstimator] = r.estimator;
    j[keys::kFailure] = r.failure.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.failure);
    j[keys::kObservabilityStateDim] = r.state_dim;
    j[keys::kObservabilityNullspaceDim] = r.nullspace_dim;
    j[keys::kObservabilityTolerance] = tolerance;
    j[keys::kObservabilitySmallest] = r.smallest;  // smallest first
    j[keys::kObservabilityLargest] = r.largest_singular_value;
    j[keys::kObservabilityAngleToTrue] = angle(r.angle_to_true_rad);
    j[keys::kObservabilityWeakest3AngleToTrue] = angle(r.weakest3_angle_to_true_rad);
    out.push_back(j);
  }
  nlohmann::json j;
  j[keys::kVersion] = version();
  j[keys::kInput] = input;
  j[keys::kPoses] = recording.steps.size();
  j[keys::kObservabilityHasTruth] = recording.hasTruth();
  j[keys::kObservabilityRows] = out;
  return j;
}

}  // namespace ocslam::output
