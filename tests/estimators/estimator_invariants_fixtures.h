#pragma once
// The helpers shared by the tiers of estimator_invariants_*test.cpp (tests/README.md).

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstring>

#include "ocslam/registry/estimator_registry.h"
#include "ocslam/replay/evaluation.h"
#include "ocslam/replay/monte_carlo.h"
#include "ocslam/sim/simulator.h"
namespace ocslam {
namespace {

class EveryEstimator : public ::testing::TestWithParam<std::string> {};
}  // namespace

}  // namespace ocslam
