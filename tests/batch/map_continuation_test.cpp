// The continuation on the stiff lateral sigma shared by the batch MAP and the isam-like
// re-solves (batch/map_continuation.h): the schedule of stage sigmas for given options, and
// that the solve runs one stage per sigma with the factors reading the stage's sigma.

#include "ocslam/batch/map_continuation.h"

#include <gtest/gtest.h>

#include <vector>

namespace ocslam::batch {
namespace {

TEST(LateralSigmaSchedule, DefaultOptionsGiveThreeStages) {
  // MapOptions' and IsamLikeOptions' defaults: 1e-2 down by 100 to 1e-6 (docs/map.md).
  const std::vector<double> s = lateralSigmaSchedule(true, 1e-2, 100.0, 1e-6);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0], 1e-2);
  EXPECT_EQ(s[1], 1e-2 / 100.0);
  EXPECT_EQ(s[2], 1e-6);  // the last stage is exactly the final sigma
}

TEST(LateralSigmaSchedule, FullRankModelsNeedOneStage) {
  EXPECT_EQ(lateralSigmaSchedule(false, 1e-2, 100.0, 1e-6), std::vector<double>{1e-6});
}

TEST(LateralSigmaSchedule, AStartAtOrBelowTheFinalSigmaIsOneStage) {
  EXPECT_EQ(lateralSigmaSchedule(true, 1e-6, 100.0, 1e-6), std::vector<double>{1e-6});
  EXPECT_EQ(lateralSigmaSchedule(true, 1e-8, 100.0, 1e-6), std::vector<double>{1e-6});
}

TEST(LateralSigmaSchedule, AStepOvershootingTheFinalSigmaEndsAtIt) {
  // 1e-2, 1e-2 / 30, 1e-2 / 900 are above 1e-5; the next (3.7e-7) is not: the final follows.
  const std::vector<double> s = lateralSigmaSchedule(true, 1e-2, 30.0, 1e-5);
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[0], 1e-2);
  EXPECT_EQ(s[1], 1e-2 / 30.0);
  EXPECT_EQ(s[2], 1e-2 / 30.0 / 30.0);
  EXPECT_EQ(s[3], 1e-5);
}

// r = (x - 1) / sigma with sigma read at every evaluation, like OdometryFactor's stiff direction;
// the evaluation fails for sigma <= 0.
struct StiffResidual {
  explicit StiffResidual(const double* sigma, std::vector<double>* seen)
      : sigma_(sigma), seen_(seen) {}
  bool operator()(const double* x, double* r, double** jacobians) const {
    seen_->push_back(*sigma_);
    if (!(*sigma_ > 0.0)) return false;
    r[0] = (x[0] - 1.0) / *sigma_;
    if (jacobians && jacobians[0]) jacobians[0][0] = 1.0 / *sigma_;
    return true;
  }
  const double* sigma_;
  std::vector<double>* seen_;
};

class StiffCost final : public ceres::SizedCostFunction<1, 1> {
 public:
  StiffCost(const double* sigma, std::vector<double>* seen) : f_(sigma, seen) {}
  bool Evaluate(double const* const* x, double* r, double** jacobians) const override {
    return f_(x[0], r, jacobians);
  }

 private:
  StiffResidual f_;
};

TEST(SolveContinuation, RunsOneSolvePerStageAtItsSigma) {
  double sigma = -1.0;
  std::vector<double> seen;
  double x = 5.0;
  ceres::Problem problem;
  problem.AddResidualBlock(new StiffCost(&sigma, &seen), nullptr, &x);
  ceres::Solver::Options so;
  so.logging_type = ceres::SILENT;
  const std::vector<double> schedule = lateralSigmaSchedule(true, 1e-1, 10.0, 1e-3);
  ASSERT_EQ(schedule.size(), 3u);

  std::vector<std::size_t> before, after;
  std::vector<double> after_sigma;
  ContinuationHooks hooks;
  hooks.before_stage = [&](std::size_t stage, double s) {
    EXPECT_EQ(s, sigma);  // already set for the stage
    EXPECT_EQ(s, schedule[stage]);
    before.push_back(stage);
    seen.clear();
  };
  hooks.after_stage = [&](std::size_t stage, double s, const ceres::Solver::Summary& summary) {
    EXPECT_TRUE(summary.IsSolutionUsable());
    ASSERT_FALSE(seen.empty());
    for (double v : seen) EXPECT_EQ(v, s);  // every evaluation of the stage read its sigma
    after.push_back(stage);
    after_sigma.push_back(s);
  };
  const ceres::Solver::Summary last = solveContinuation(so, &problem, schedule, &sigma, hooks);
  EXPECT_EQ(before, (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(after, before);
  EXPECT_EQ(after_sigma, schedule);
  EXPECT_EQ(sigma, 1e-3);  // left at the last stage's
  EXPECT_TRUE(last.IsSolutionUsable());
  EXPECT_NEAR(x, 1.0, 1e-6);
}

TEST(SolveContinuation, StopsAfterAnUnusableStage) {
  // The first stage's evaluation fails: its solution is not usable, and no other stage runs.
  double sigma = 0.0;
  std::vector<double> seen;
  double x = 5.0;
  ceres::Problem problem;
  problem.AddResidualBlock(new StiffCost(&sigma, &seen), nullptr, &x);
  ceres::Solver::Options so;
  so.logging_type = ceres::SILENT;
  int stages = 0;
  ContinuationHooks hooks;
  hooks.after_stage = [&](std::size_t, double, const ceres::Solver::Summary&) { ++stages; };
  const ceres::Solver::Summary last =
      solveContinuation(so, &problem, {0.0, 1.0, 1e-3}, &sigma, hooks);
  EXPECT_EQ(stages, 1);
  EXPECT_FALSE(last.IsSolutionUsable());
  EXPECT_EQ(sigma, 0.0);
}

TEST(SolveContinuation, HooksAreOptional) {
  double sigma = 0.0;
  std::vector<double> seen;
  double x = -3.0;
  ceres::Problem problem;
  problem.AddResidualBlock(new StiffCost(&sigma, &seen), nullptr, &x);
  ceres::Solver::Options so;
  so.logging_type = ceres::SILENT;
  const ceres::Solver::Summary last = solveContinuation(so, &problem, {1e-2, 1e-4}, &sigma);
  EXPECT_TRUE(last.IsSolutionUsable());
  EXPECT_EQ(sigma, 1e-4);
  EXPECT_NEAR(x, 1.0, 1e-6);
}

}  // namespace
}  // namespace ocslam::batch
