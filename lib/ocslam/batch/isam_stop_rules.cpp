#include "ocslam/batch/isam_stop_rules.h"

#include <algorithm>
#include <cmath>

#include "ocslam/batch/isam_like_options.h"

namespace ocslam::batch {

StopRuleOptions stopRuleOptions(const IsamLikeOptions& options) {
  StopRuleOptions rules;
  rules.step_tolerance = options.step_tolerance;
  rules.stall_step = options.stall_step;
  rules.accuracy = options.accuracy;
  rules.cost_floor = options.cost_floor;
  return rules;
}

bool GaussNewtonStopRules::accepts(double cost) const {
  return cost <= previous_cost_ * (1.0 + kCostRise);
}

void GaussNewtonStopRules::restart(double cost) {
  previous_cost_ = cost;
  last_step_ = std::numeric_limits<double>::infinity();
}

StopVerdict GaussNewtonStopRules::accept(double cost, double step_norm) {
  StopVerdict verdict;
  // 2. Stalled: the last step was small and the cost no longer falls, i.e. the iteration
  // reached its rounding floor (about 1e-9 m in the smoother, from the stiff lateral sigma).
  verdict.stalled = last_step_ <= options_.stall_step && cost >= previous_cost_ * (1.0 - kCostFall);
  const double cost_change = std::abs(previous_cost_ - cost);
  previous_cost_ = cost;
  // 3. Linear contraction: with rho = |step| / |last step| < 1 the estimate lies about
  // rho / (1 - rho) |step| from the optimum.
  const double rho = step_norm / last_step_;
  verdict.accurate =
      std::isfinite(last_step_) && rho < 1.0 && rho / (1.0 - rho) * step_norm <= options_.accuracy;
  // 4. At the noise floor: the steps no longer contract and the cost changes by at most
  // cost_floor relative, twice in a row. The solve's rounding then dominates the step: further
  // iterations only wander.
  floor_count_ = std::isfinite(last_step_) && !(rho < kNoContraction) &&
                         cost_change <= options_.cost_floor * std::max(cost, kTinyCost)
                     ? floor_count_ + 1
                     : 0;
  verdict.at_floor = floor_count_ >= kFloorIterations;
  // 1. The step itself is below tolerance.
  verdict.small_step = step_norm <= options_.step_tolerance;
  last_step_ = step_norm;
  return verdict;
}

}  // namespace ocslam::batch
