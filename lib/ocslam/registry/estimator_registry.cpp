#include "ocslam/registry/estimator_registry.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "ocslam/estimators/constant_size_ukf.h"
#include "ocslam/estimators/ekf.h"
#include "ocslam/estimators/full_state_ukf.h"
#include "ocslam/batch/isam_like.h"

namespace ocslam::registry {

using estimators::ConstantSizeUkf;
using estimators::Ekf;
using estimators::Estimator;
using estimators::EstimatorOptions;
using estimators::FullStateUkf;
using estimators::LinearizationPoint;
using estimators::RegressionPolicy;
using batch::IsamLike;

bool onlyWhenNamed(const std::string& name) { return name == "isam-like"; }

const std::vector<std::string>& estimatorNames() {
  static const std::vector<std::string> names = {"ideal-ekf", "std-ekf", "fej-ekf",  "oc-ekf",
                                                 "std-ukf",   "oc-ukf",  "full-ukf", "isam-like"};
  return names;
}

std::unique_ptr<Estimator> makeEstimator(const std::string& name, const EstimatorOptions& o) {
  if (name == "ideal-ekf") return std::make_unique<Ekf>(LinearizationPoint::kIdeal, o);
  if (name == "std-ekf") return std::make_unique<Ekf>(LinearizationPoint::kStandard, o);
  if (name == "fej-ekf") return std::make_unique<Ekf>(LinearizationPoint::kFirstEstimates, o);
  if (name == "oc-ekf")
    return std::make_unique<Ekf>(LinearizationPoint::kObservabilityConstrained, o);
  if (name == "std-ukf") return std::make_unique<ConstantSizeUkf>(RegressionPolicy::kStandard, o);
  if (name == "oc-ukf")
    return std::make_unique<ConstantSizeUkf>(RegressionPolicy::kObservabilityConstrained, o);
  if (name == "full-ukf") return std::make_unique<FullStateUkf>(o);
  if (name == "isam-like") return std::make_unique<IsamLike>(o);
  throw std::invalid_argument(
      "unknown estimator '" + name + "' (expected one of: ideal-ekf, " +
      "std-ekf, fej-ekf, oc-ekf, std-ukf, oc-ukf, full-ukf, isam-like, all)");
}

std::vector<std::string> parseEstimatorList(const std::string& list, bool has_truth) {
  std::string s = list;
  std::replace(s.begin(), s.end(), ',', ' ');
  std::istringstream in(s);
  std::vector<std::string> out;
  std::string tok;
  auto add = [&](const std::string& n) {
    if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
  };
  while (in >> tok) {
    if (tok == "all") {
      for (const std::string& n : estimatorNames())
        if ((n != "ideal-ekf" || has_truth) && !onlyWhenNamed(n)) add(n);
      continue;
    }
    if (std::find(estimatorNames().begin(), estimatorNames().end(), tok) == estimatorNames().end())
      throw std::invalid_argument("unknown estimator '" + tok +
                                  "' (expected one of: ideal-ekf, std-ekf, fej-ekf, oc-ekf, "
                                  "std-ukf, oc-ukf, full-ukf, isam-like, all)");
    if (tok == "ideal-ekf" && !has_truth)
      throw std::invalid_argument("ideal-ekf needs a recording with TRUTH lines");
    add(tok);
  }
  if (out.empty()) throw std::invalid_argument("no estimator named in '" + list + "'");
  return out;
}

}  // namespace ocslam::registry
