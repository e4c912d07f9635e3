#pragma once
// Estimator names as the apps accept them, and construction by name.

#include <memory>
#include <string>
#include <vector>

#include "ocslam/estimators/estimator.h"

namespace ocslam::registry {

/// Every estimator name, in report order.
const std::vector<std::string>& estimatorNames();
/// Builds an estimator by name; throws std::invalid_argument for an unknown name.
std::unique_ptr<estimators::Estimator> makeEstimator(const std::string& name, const estimators::EstimatorOptions& options);
/// True for the estimators "all" leaves out: isam-like (a smoother, far slower than the
/// filters) runs only when named ("all,isam-like").
bool onlyWhenNamed(const std::string& name);
/// Parses a comma- or space-separated list; "all" expands to every estimator the recording
/// supports (`has_truth` decides ideal-ekf) except the onlyWhenNamed ones. Throws
/// std::invalid_argument on unknown names.
std::vector<std::string> parseEstimatorList(const std::string& list, bool has_truth);

}  // namespace ocslam::registry
