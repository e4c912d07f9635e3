// One invariant suite, run against every estimator (as manif runs one suite against every
// group): finite, symmetric, positive semi-definite covariance at every step; zero-noise
// recordings reproduce the truth; repeated runs are bit-identical; and a short Monte-Carlo
// study reproduces the paper's consistency ranking.
// This file holds the soak-tier cases (tests/README.md); the topic's other tiers are in
// estimator_invariants_test.cpp.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstring>

#include "estimator_invariants_fixtures.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/replay/evaluation.h"
#include "ocslam/replay/monte_carlo.h"
#include "ocslam/sim/simulator.h"
namespace ocslam {
namespace {

INSTANTIATE_TEST_SUITE_P(Invariants, EveryEstimator,
                         ::testing::ValuesIn(registry::estimatorNames()), [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (c == '-' || c == '.') c = '_';
                           return n;
                         });

// Numerical health over a long run (docs/reliability.md): 398 loops of the Table I circle,
// 100 000 poses and about 2.3 x 10^5 updates, through the replay's health checks (cheap ones at
// every step, the full PSD test every 100 steps). No estimator may fail a check or produce a NaN.
TEST_P(EveryEstimator, HundredThousandStepRunStaysHealthy) {
  if (registry::onlyWhenNamed(GetParam()))
    GTEST_SKIP() << GetParam() << " is a smoother whose cost grows with the trajectory (about "
                 << "quadratically); a 10^5-step run would take an hour";
  sim::CircleScenario sc;
  sc.loops = 398;
  const core::Recording rec = sim::simulate(sc, 100);
  ASSERT_GE(rec.steps.size(), 100000u);
  const replay::EstimatorRun run = replay::runAndScore(rec, GetParam(), {});
  EXPECT_EQ(run.failure_step, -1) << GetParam() << ": " << run.failure_reason;
  ASSERT_EQ(run.result.trajectory.size(), rec.steps.size());
  EXPECT_TRUE(run.result.trajectory.back().x.allFinite());
  EXPECT_TRUE(run.result.trajectory.back().P.allFinite());
  for (const auto& [id, m] : run.result.final_map) EXPECT_TRUE(m.p.allFinite()) << id;
  EXPECT_EQ(run.result.counters.propagations, static_cast<std::int64_t>(rec.steps.size()) - 1);
  EXPECT_GT(run.result.counters.updates, 200000);
}
}  // namespace

}  // namespace ocslam
