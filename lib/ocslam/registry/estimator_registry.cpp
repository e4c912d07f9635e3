#include "ocslam/registry/estimator_registry.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "ocslam/batch/isam16.h"
#include "ocslam/batch/isam_like.h"
#include "ocslam/estimators/constant_size_ukf.h"
#include "ocslam/estimators/ekf.h"
#include "ocslam/estimators/full_state_ukf.h"

namespace ocslam::registry {
namespace {

using batch::Isam16;
using batch::IsamLike;
using estimators::ConstantSizeUkf;
using estimators::Ekf;
using estimators::Estimator;
using estimators::EstimatorOptions;
using estimators::FullStateUkf;
using estimators::LinearizationPoint;
using estimators::RegressionPolicy;

// Capability flags of a table row (EstimatorDescriptor's booleans, in its order).
enum Capability : unsigned {
  kNeedsTruth = 1u << 0,
  kLooksAhead = 1u << 1,
  kLogsJacobians = 1u << 2,
  kInAll = 1u << 3,
  kBearingOnly = 1u << 4,
  kConstantSize = 1u << 5,
  kSigmaPoints = 1u << 6,
};

/// A factory of E built as E(args..., options).
template <class E, class... Args>
EstimatorFactory factory(Args... args) {
  return [=](const EstimatorOptions& o) -> std::unique_ptr<Estimator> {
    return std::make_unique<E>(args..., o);
  };
}

EstimatorDescriptor row(const char* name, unsigned caps, const char* description,
                        EstimatorFactory make) {
  EstimatorDescriptor d;
  d.name = name;
  d.description = description;
  d.make = std::move(make);
  d.needs_truth = (caps & kNeedsTruth) != 0;
  d.looks_ahead_at_next_ids = (caps & kLooksAhead) != 0;
  d.logs_jacobians = (caps & kLogsJacobians) != 0;
  d.in_all = (caps & kInAll) != 0;
  d.supports_bearing_only = (caps & kBearingOnly) != 0;
  d.constant_size = (caps & kConstantSize) != 0;
  d.uses_sigma_points = (caps & kSigmaPoints) != 0;
  return d;
}

/// The built-in estimators, in report order: the one place their names are written
/// (docs/estimators.md describes them).
std::vector<EstimatorDescriptor> builtInRows() {
  constexpr unsigned kFilter = kLogsJacobians | kInAll | kBearingOnly | kConstantSize;
  return {
      row("ideal-ekf", kFilter | kNeedsTruth,
          "EKF with every Jacobian at the true states (needs TRUTH lines)",
          factory<Ekf>(LinearizationPoint::kIdeal)),
      row("std-ekf", kFilter, "standard EKF: Jacobians at the latest estimates",
          factory<Ekf>(LinearizationPoint::kStandard)),
      row("fej-ekf", kFilter, "first-estimates Jacobian EKF",
          factory<Ekf>(LinearizationPoint::kFirstEstimates)),
      row("oc-ekf", kFilter | kLooksAhead,
          "observability-constrained EKF (reads the next pose's landmark ids)",
          factory<Ekf>(LinearizationPoint::kObservabilityConstrained)),
      row("std-ukf", kFilter | kSigmaPoints, "quadratic-complexity UKF (Section IV)",
          factory<ConstantSizeUkf>(RegressionPolicy::kStandard)),
      row("oc-ukf", kFilter | kSigmaPoints, "observability-constrained UKF (Algorithm 1)",
          factory<ConstantSizeUkf>(RegressionPolicy::kObservabilityConstrained)),
      row("full-ukf", kInAll | kBearingOnly | kSigmaPoints,
          "naive UKF over the whole state: cubic per step", factory<FullStateUkf>()),
      row("isam-like", 0, "incremental smoother with periodic full re-solves (only when named)",
          factory<IsamLike>()),
      row("isam-1.6", 0,
          "iSAM 1.6 with the paper's standard parameters: stale rows between batch steps "
          "(only when named)",
          factory<Isam16>()),
  };
}

struct Table {
  std::vector<EstimatorDescriptor> rows = builtInRows();
  std::vector<std::string> names;
  Table() {
    for (const EstimatorDescriptor& d : rows) names.push_back(d.name);
  }
};

Table& table() {
  static Table t;
  return t;
}

/// ", "-joined names, then ", all" (the message the apps have always printed).
std::string expectedNames() {
  std::string s;
  for (const std::string& n : estimatorNames()) s += n + ", ";
  return s + "all";
}

std::invalid_argument unknownEstimator(const std::string& name) {
  return std::invalid_argument("unknown estimator '" + name +
                               "' (expected one of: " + expectedNames() + ")");
}

const EstimatorDescriptor* lookUp(const std::string& name) {
  for (const EstimatorDescriptor& d : table().rows)
    if (d.name == name) return &d;
  return nullptr;
}

}  // namespace

const std::vector<EstimatorDescriptor>& estimatorDescriptors() { return table().rows; }

const EstimatorDescriptor& findEstimator(const std::string& name) {
  const EstimatorDescriptor* d = lookUp(name);
  if (!d) throw unknownEstimator(name);
  return *d;
}

void registerEstimator(EstimatorDescriptor descriptor) {
  const std::string& n = descriptor.name;
  // A letter or digit first, then letters, digits, '-' and '.' (a version: isam-1.6): it
  // becomes a file name and a table column (docs/reliability.md).
  const auto allowed = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '.';
  };
  const bool well_formed =
      !n.empty() && n[0] != '-' && n[0] != '.' && std::all_of(n.begin(), n.end(), allowed);
  if (!well_formed)
    throw std::invalid_argument("estimator name '" + n + "' is not [a-z0-9][a-z0-9.-]*");
  if (n == "all") throw std::invalid_argument("estimator name 'all' is reserved");
  if (lookUp(n)) throw std::invalid_argument("estimator '" + n + "' is already registered");
  if (!descriptor.make) throw std::invalid_argument("estimator '" + n + "' has no factory");
  Table& t = table();
  t.names.push_back(n);
  t.rows.push_back(std::move(descriptor));
}

bool onlyWhenNamed(const std::string& name) {
  const EstimatorDescriptor* d = lookUp(name);
  return d && !d->in_all;
}

const std::vector<std::string>& estimatorNames() { return table().names; }

std::unique_ptr<Estimator> makeEstimator(const std::string& name, const EstimatorOptions& o) {
  return findEstimator(name).make(o);
}

std::vector<std::string> parseEstimatorList(const std::string& list, bool has_truth) {
  std::vector<std::string> out;
  auto add = [&](const std::string& n) {
    if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
  };
  // Comma-separated items, each of one or more space-separated names; with a comma, every item
  // must name something ("std-ekf,,oc-ekf" and "std-ekf," are refused).
  const bool has_comma = list.find(',') != std::string::npos;
  for (std::size_t begin = 0;;) {
    const std::size_t comma = list.find(',', begin);
    std::istringstream in(list.substr(begin, comma == std::string::npos ? comma : comma - begin));
    std::string tok;
    bool empty = true;
    while (in >> tok) {
      empty = false;
      if (tok == "all") {
        for (const EstimatorDescriptor& d : estimatorDescriptors())
          if (d.in_all && (!d.needs_truth || has_truth)) add(d.name);
        continue;
      }
      const EstimatorDescriptor* d = lookUp(tok);
      if (!d) throw unknownEstimator(tok);
      if (d->needs_truth && !has_truth)
        throw std::invalid_argument(tok + " needs a recording with TRUTH lines");
      add(tok);
    }
    if (empty && has_comma)
      throw std::invalid_argument("empty item in the estimator list '" + list + "'");
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  if (out.empty()) throw std::invalid_argument("no estimator named in '" + list + "'");
  return out;
}

}  // namespace ocslam::registry
