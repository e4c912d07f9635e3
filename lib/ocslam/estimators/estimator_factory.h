#pragma once
// Estimator names as the apps accept them, and construction by name.

#include <memory>
#include <string>
#include <vector>

#include "ocslam/estimators/estimator.h"

namespace ocslam::estimators {

/// Every estimator name, in report order.
const std::vector<std::string>& estimatorNames();
/// Builds an estimator by name; throws std::invalid_argument for an unknown name.
std::unique_ptr<Estimator> makeEstimator(const std::string& name, const EstimatorOptions& options);
/// Parses a comma- or space-separated list; "all" expands to every estimator the recording
/// supports (`has_truth` decides ideal-ekf). Throws std::invalid_argument on unknown names.
std::vector<std::string> parseEstimatorList(const std::string& list, bool has_truth);

}  // namespace ocslam::estimators
