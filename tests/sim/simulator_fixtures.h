#pragma once
// The helpers shared by the tiers of simulator_*test.cpp (tests/README.md).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "ocslam/core/angles.h"
#include "ocslam/io/corner_log.h"
#include "ocslam/sim/simulator.h"
#include "test_support.h"
namespace ocslam {
namespace {

using core::kPi;

inline sim::CircleScenario shortCircle(int loops = 2) {
  sim::CircleScenario s;
  s.loops = loops;
  return s;
}
}  // namespace

}  // namespace ocslam
