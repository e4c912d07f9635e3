#pragma once
// The helpers shared by the tiers of bearing_only_*test.cpp (tests/README.md).

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <nlohmann/json.hpp>

#include "linearization_points.h"
#include "ocslam/app/montecarlo_command.h"
#include "ocslam/core/angles.h"
#include "ocslam/estimators/constant_size_ukf.h"
#include "ocslam/estimators/delayed_initializer.h"
#include "ocslam/estimators/ekf.h"
#include "ocslam/eval/observability.h"
#include "ocslam/models/range_bearing_model.h"
#include "ocslam/models/unicycle_model.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/replay/evaluation.h"
#include "ocslam/replay/monte_carlo.h"
#include "ocslam/replay/replay_engine.h"
#include "ocslam/sim/simulator.h"
#include "test_support.h"
namespace ocslam {
namespace {

using estimators::DelayedInitializer;
using estimators::DelayedInitOptions;
using estimators::Triangulation;

/// Every estimator whose descriptor says it runs with a bearing-only model.
std::vector<std::string> bearingOnlyEstimators();

/// Every estimator whose descriptor says it runs with a bearing-only model (not isam-like: its
/// batch factors are range-bearing and Cartesian only).
inline std::vector<std::string> bearingOnlyEstimators() {
  std::vector<std::string> names;
  for (const registry::EstimatorDescriptor& d : registry::estimatorDescriptors())
    if (d.supports_bearing_only) names.push_back(d.name);
  return names;
}
}  // namespace

}  // namespace ocslam
