#pragma once
// The estimator table: one descriptor per estimator (its name as the apps accept it, a one-line
// description, its factory and its capabilities), and everything that works by name on top of
// it: construction, the lists of the apps' --filters option, and what the apps and tests ask
// of an estimator (does it need truth, log Jacobians, run with bearing-only models, ...).
//
// Adding an estimator:
//   1. Write the class (estimators/ for a filter, batch/ for a smoother), a subclass of
//      estimators::Estimator whose name() returns the new name (lower case, digits, '-', and
//      '.' after the first character: isam-1.6).
//      If its propagation reads the next pose's landmark ids (as the OC-EKF does), override
//      Estimator::readsUpcomingLandmarkIds() and setUpcomingLandmarkIds(); the replay engine
//      then hands them over before each propagation.
//   2. Add one row to the table in estimator_registry.cpp (builtInRows): name, description,
//      factory, capabilities. Nothing else names an estimator: the apps' --filters, "all",
//      the error messages and the tests that run every estimator follow the table.
//   3. tests/estimator_registry_test.cpp checks the row (unique name, the factory builds an
//      estimator of that name, the capabilities agree with the estimator's own answers); add
//      an expectation there if the new estimator has a capability the others lack.
// An estimator outside this tree is added at run time with registerEstimator() (before any
// thread looks estimators up), after which makeEstimator and parseEstimatorList know it.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ocslam/estimators/estimator.h"

namespace ocslam::registry {

using EstimatorFactory =
    std::function<std::unique_ptr<estimators::Estimator>(const estimators::EstimatorOptions&)>;

/// What the apps and tests need to know of an estimator without building it.
struct EstimatorDescriptor {
  std::string name;         ///< [a-z0-9][a-z0-9.-]*, as the apps accept it; the estimator's name()
  std::string description;  ///< one line
  EstimatorFactory make;    ///< builds the estimator with the given options
  /// Runs only on recordings with TRUTH lines (Estimator::needsTruth()).
  bool needs_truth = false;
  /// Its propagation reads the next pose's landmark ids (Estimator::readsUpcomingLandmarkIds()).
  bool looks_ahead_at_next_ids = false;
  /// Keeps a Jacobian log (EstimatorOptions::log_jacobians) for the observability matrix (54).
  bool logs_jacobians = false;
  /// Part of "all"; an estimator that is not runs only when named (isam-like: a smoother, far
  /// slower than the filters).
  bool in_all = false;
  /// Runs with a bearing-only measurement model (through the delayed initialisation).
  bool supports_bearing_only = false;
  /// Runs the shared constant-size filter loop (estimators::LandmarkFilter): EKF cost per step.
  bool constant_size = false;
  /// Linearises by sigma points (a UKF): counts Cholesky jitters.
  bool uses_sigma_points = false;
};

/// Every estimator, in report order: the built-in rows, then the registered ones. The
/// references stay valid until the next registerEstimator().
const std::vector<EstimatorDescriptor>& estimatorDescriptors();
/// The descriptor named `name`; throws std::invalid_argument naming the valid names.
const EstimatorDescriptor& findEstimator(const std::string& name);
/// Adds an estimator built outside this table (not thread-safe: register before any lookup on
/// another thread). Throws std::invalid_argument for a name that is empty, not
/// [a-z0-9][a-z0-9.-]*,
/// "all" or already taken, and for a missing factory.
void registerEstimator(EstimatorDescriptor descriptor);

/// Every estimator name, in report order.
const std::vector<std::string>& estimatorNames();
/// Builds an estimator by name; throws std::invalid_argument for an unknown name.
std::unique_ptr<estimators::Estimator> makeEstimator(const std::string& name,
                                                     const estimators::EstimatorOptions& options);
/// True for the estimators "all" leaves out (!in_all): isam-like runs only when named
/// ("all,isam-like"). False for an unknown name.
bool onlyWhenNamed(const std::string& name);
/// Parses a comma- or space-separated list; "all" expands to every in_all estimator the
/// recording supports (`has_truth` decides the needs_truth ones). Throws std::invalid_argument
/// on unknown names, empty items ("std-ekf,,oc-ekf"), a needs_truth estimator named without
/// truth, and a list naming none.
std::vector<std::string> parseEstimatorList(const std::string& list, bool has_truth);

}  // namespace ocslam::registry
