#pragma once
// The stop rules of the batch step's Gauss-Newton iteration (docs/estimators.md, "Incremental
// smoothing (isam-like)", "Relinearisation policy"), a policy object fed one iteration at a time
// with its cost and the infinity norm of its step; no graph, no Ceres, so that a toy
// least-squares problem can trigger each rule (tests/isam_stop_rules_test.cpp). Near the
// optimum Gauss-Newton contracts linearly, each step rho = |step_i| / |step_i-1| times the last,
// so the estimate lies about rho / (1 - rho) |step_i| from the optimum.

#include <limits>

namespace ocslam::batch {

struct IsamLikeOptions;

/// The rules' tolerances (IsamLikeOptions' of the same names).
struct StopRuleOptions {
  double step_tolerance = 1e-10;  ///< 1. a step at most this (m, rad): converged
  double stall_step = 1e-6;       ///< 2. after a step at most this, a cost that no longer falls
  double accuracy = 1e-7;         ///< 3. rho / (1 - rho) |step| at most this (0: never)
  double cost_floor = 1e-12;  ///< 4. twice no contraction, cost changes this relative (0: never)
};

/// The tolerances of `options`.
StopRuleOptions stopRuleOptions(const IsamLikeOptions& options);

/// The rules that hold after an accepted iteration; any one of them stops it.
struct StopVerdict {
  bool small_step = false;  ///< 1. the step is at most step_tolerance
  bool stalled = false;     ///< 2. the last step was at most stall_step and the cost did not fall
  bool accurate = false;    ///< 3. the estimated distance to the optimum is at most accuracy
  bool at_floor = false;    ///< 4. at the cost floor of the solve's rounding (cost_floor)
  bool stop() const { return small_step || stalled || accurate || at_floor; }
};

class GaussNewtonStopRules {
 public:
  explicit GaussNewtonStopRules(const StopRuleOptions& options) : options_(options) {}

  /// Whether an iteration at `cost` may go on: the cost has not risen over the last accepted
  /// one by more than rounding (kCostRise). Otherwise the caller backtracks.
  bool accepts(double cost) const;
  /// After a backtracked step that reached `cost`: the iteration restarts there, with no last
  /// step (the next iteration's contraction is unknown).
  void restart(double cost);
  /// An accepted iteration at `cost` (accepts(cost)) whose step has infinity norm `step_norm`:
  /// the rules that hold. The step becomes the last one.
  StopVerdict accept(double cost, double step_norm);
  /// The last accepted step's norm (infinite before the first and after a restart).
  double lastStep() const { return last_step_; }

  /// A cost that rose by at most this relative amount is rounding, not divergence.
  static constexpr double kCostRise = 1e-6;
  /// A cost that fell by less than this relative amount did not fall (double rounding, 1e-16,
  /// summed over the factors).
  static constexpr double kCostFall = 1e-14;
  /// Rule 4's relative test scales a cost of at least this, so a zero cost (exact data) too.
  static constexpr double kTinyCost = 1e-300;
  /// Rule 4: steps whose ratio is at least this do not contract ...
  static constexpr double kNoContraction = 0.5;
  /// ... this many iterations in a row.
  static constexpr int kFloorIterations = 2;

 private:
  StopRuleOptions options_;
  double previous_cost_ = std::numeric_limits<double>::infinity();
  double last_step_ = std::numeric_limits<double>::infinity();
  int floor_count_ = 0;  ///< iterations in a row that met rule 4's test
};

}  // namespace ocslam::batch
