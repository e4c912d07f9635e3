#pragma once
// Monte-Carlo studies (the paper's Tables I-II): M runs of a simulated scenario, every
// estimator on the same data of each run, runs spread over threads. Results are folded into
// the accumulators strictly in run order, so they are identical whatever the thread count.
// Run i simulates with seed runSeed(seed, i); the map is the scenario's fixed map_seed.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ocslam/core/recording.h"
#include "ocslam/estimators/estimator.h"
#include "ocslam/eval/truth_metrics.h"

namespace ocslam::replay {

struct MonteCarloOptions {
  int runs = 50;
  std::uint64_t seed = 1;
  int threads = 1;
  /// Run indices [first_run, first_run + runs) (shards of a bigger study).
  int first_run = 0;
  estimators::EstimatorOptions estimator;
  /// Called after each folded run with (runs done, runs total); from a worker thread.
  std::function<void(int, int)> progress;
};

/// One run of one estimator (docs/simulation.md, "Statistics of a study").
struct RunRecord {
  int run = 0;                ///< run index in the study
  std::uint64_t seed = 0;     ///< runSeed(study seed, run)
  eval::ErrorSummary errors;  ///< this run's own averages over its steps (zero when failed)
  bool failed = false;        ///< the numerical health checks failed (left out of everything)
  bool diverged = false;      ///< eval::hasDiverged on its pose NEES (kept in the means)
  /// The thread CPU time of this estimator's calls in this run (failed runs too); absent only
  /// when read back from a partial written before it was recorded (docs/outputs.md).
  std::optional<double> cpu_time_s;
};

struct MonteCarloEstimatorResult {
  std::string name;
  eval::MonteCarloAccumulator accumulator;  ///< every run that did not fail
  /// The runs that neither failed nor diverged (mean_without_diverged).
  eval::MonteCarloAccumulator accumulator_without_diverged;
  std::vector<RunRecord> per_run;  ///< in run order
  int diverged_runs = 0;
  double cpu_time_s = 0;  ///< total over runs (thread CPU time of the estimator calls)
  long long outliers_rejected = 0;
  long long cholesky_jitters = 0;
  /// Runs whose state failed the numerical health checks (diverged); they are left out of the
  /// averages and counted here.
  int failed_runs = 0;
};

struct MonteCarloResult {
  std::vector<MonteCarloEstimatorResult> estimators;
  std::vector<double> step_times;  ///< t of every pose (from the first run)
  double wall_time_s = 0;
  int runs = 0;
  int first_run = 0;  ///< index of the first run (options.first_run)
};

/// Shard K of N (1-based K) of a study: `--shard K/N`.
struct Shard {
  int index = 1, count = 1;
};
/// Parses "K/N" (1 <= K <= N); throws std::invalid_argument otherwise.
Shard parseShard(const std::string& text);
/// The run indices [first, last) of `shard` among `total_runs`: contiguous blocks
/// [floor((K-1) M / N), floor(K M / N)), so the N shards are disjoint and cover [0, M) in order.
std::pair<int, int> shardRuns(int total_runs, const Shard& shard);

/// The seed of run i of a study with seed `seed` (splitmix64 of both).
std::uint64_t runSeed(std::uint64_t seed, int run);

/// Runs the study. `simulate_run(seed)` produces the recording of one run.
MonteCarloResult runMonteCarlo(const std::function<core::Recording(std::uint64_t)>& simulate_run,
                               const std::vector<std::string>& estimator_names,
                               const MonteCarloOptions& options);

}  // namespace ocslam::replay
