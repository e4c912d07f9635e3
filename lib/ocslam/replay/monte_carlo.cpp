#include "ocslam/replay/monte_carlo.h"

#include <atomic>
#include <chrono>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include "ocslam/eval/run_statistics.h"
#include "ocslam/replay/evaluation.h"

namespace ocslam::replay {
namespace {

struct RunOutput {
  int run = 0;
  std::uint64_t seed = 0;
  std::vector<eval::PerStepErrors> errors;  // per estimator
  std::vector<double> cpu;
  std::vector<long long> outliers, jitters;
  std::vector<char> failed;
  std::vector<double> times;
};

}  // namespace

std::uint64_t runSeed(std::uint64_t seed, int run) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (static_cast<std::uint64_t>(run) + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

Shard parseShard(const std::string& text) {
  const auto slash = text.find('/');
  const auto bad = [&]() {
    return std::invalid_argument("expected a shard K/N with 1 <= K <= N, found '" + text + "'");
  };
  if (slash == std::string::npos) throw bad();
  Shard s;
  try {
    std::size_t a = 0, b = 0;
    const std::string k = text.substr(0, slash), n = text.substr(slash + 1);
    s.index = std::stoi(k, &a);
    s.count = std::stoi(n, &b);
    if (a != k.size() || b != n.size() || k.empty() || n.empty()) throw bad();
  } catch (const std::logic_error&) {
    throw bad();
  }
  if (s.count < 1 || s.index < 1 || s.index > s.count) throw bad();
  return s;
}

std::pair<int, int> shardRuns(int total_runs, const Shard& shard) {
  const auto at = [&](int k) {
    return static_cast<int>(static_cast<long long>(total_runs) * k / shard.count);
  };
  return {at(shard.index - 1), at(shard.index)};
}

MonteCarloResult runMonteCarlo(const std::function<core::Recording(std::uint64_t)>& simulate_run,
                               const std::vector<std::string>& names,
                               const MonteCarloOptions& options) {
  const auto wall0 = std::chrono::steady_clock::now();
  MonteCarloResult result;
  result.runs = options.runs;
  result.first_run = options.first_run;
  for (const std::string& n : names) {
    MonteCarloEstimatorResult r;
    r.name = n;
    result.estimators.push_back(std::move(r));
  }

  std::atomic<int> next{0};
  std::mutex mutex;
  std::map<int, RunOutput> pending;  // finished runs waiting to be folded in order
  int next_fold = 0;
  std::exception_ptr failure;

  auto fold = [&](RunOutput&& out) {  // called with the mutex held, in run order
    for (std::size_t e = 0; e < names.size(); ++e) {
      MonteCarloEstimatorResult& r = result.estimators[e];
      RunRecord record;
      record.run = out.run;
      record.seed = out.seed;
      record.failed = out.failed[e];
      record.cpu_time_s = out.cpu[e];
      if (out.failed[e]) {
        ++r.failed_runs;  // a failed run is counted, not averaged in
      } else {
        r.accumulator.add(out.errors[e]);
        record.errors = eval::summarizeRun(out.errors[e]);
        record.diverged = eval::hasDiverged(out.errors[e].pose_nees);
        if (record.diverged)
          ++r.diverged_runs;
        else
          r.accumulator_without_diverged.add(out.errors[e]);
      }
      r.per_run.push_back(record);
      r.cpu_time_s += out.cpu[e];
      r.outliers_rejected += out.outliers[e];
      r.cholesky_jitters += out.jitters[e];
    }
    if (result.step_times.empty()) result.step_times = std::move(out.times);
  };

  EvaluationOptions evaluation;  // scored against each run's truth
  evaluation.estimator = options.estimator;
  auto worker = [&]() {
    while (true) {
      const int i = next.fetch_add(1);
      if (i >= options.runs) return;
      try {
        const std::uint64_t seed = runSeed(options.seed, options.first_run + i);
        const core::Recording rec = simulate_run(seed);
        RunOutput out;
        out.run = options.first_run + i;
        out.seed = seed;
        for (const std::string& n : names) {
          EstimatorRun run = runAndScore(rec, n, evaluation);
          out.errors.push_back(std::move(run.errors));
          out.cpu.push_back(run.result.cpu_time_s);
          out.outliers.push_back(run.result.counters.outliers_rejected);
          out.jitters.push_back(run.result.counters.cholesky_jitters);
          out.failed.push_back(run.failure_step >= 0);
        }
        for (const core::Step& s : rec.steps) out.times.push_back(s.t);
        std::lock_guard<std::mutex> lock(mutex);
        pending.emplace(i, std::move(out));
        while (!pending.empty() && pending.begin()->first == next_fold) {
          fold(std::move(pending.begin()->second));
          pending.erase(pending.begin());
          ++next_fold;
          if (options.progress) options.progress(next_fold, options.runs);
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        next.store(options.runs);
        return;
      }
    }
  };

  const int threads = std::max(1, std::min(options.threads, options.runs));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return result;
}

}  // namespace ocslam::replay
