#pragma once
// What ocslam-observability writes (docs/observability.md): its rows as CSV and as JSON.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ocslam/core/recording.h"
#include "ocslam/replay/observability_study.h"

namespace ocslam::output {

/// The "%.6g" text of an angle, or `none` for an unavailable one (< 0).
std::string angleText(double angle, const char* none);

/// step,estimator,nullspace_dim,the four smallest relative singular values,
/// angle_to_true_rad,weakest3_angle_to_true_rad; one line per row.
std::string observabilityCsv(const std::vector<replay::ObservabilityRow>& rows);

/// {"version", "input", "poses", "has_truth", "rows": [...]} with the six smallest values.
nlohmann::json observabilityJson(const std::string& input, const core::Recording& recording,
                                 double tolerance,
                                 const std::vector<replay::ObservabilityRow>& rows);

}  // namespace ocslam::output
