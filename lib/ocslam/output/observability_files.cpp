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
    j["step"] = r.step;
    j["estimator"] = r.estimator;
    j["failure"] = r.failure.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.failure);
    j["state_dim"] = r.state_dim;
    j["nullspace_dim"] = r.nullspace_dim;
    j["relative_tolerance"] = tolerance;
    j["smallest_relative_singular_values"] = r.smallest;  // smallest first
    j["largest_singular_value"] = r.largest_singular_value;
    j["angle_to_true_rad"] = angle(r.angle_to_true_rad);
    j["weakest3_angle_to_true_rad"] = angle(r.weakest3_angle_to_true_rad);
    out.push_back(j);
  }
  nlohmann::json j;
  j[keys::kVersion] = version();
  j[keys::kInput] = input;
  j[keys::kPoses] = recording.steps.size();
  j["has_truth"] = recording.hasTruth();
  j["rows"] = out;
  return j;
}

}  // namespace ocslam::output
