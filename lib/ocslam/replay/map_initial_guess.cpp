#include "ocslam/replay/map_initial_guess.h"

#include <algorithm>
#include <chrono>
#include <vector>

#include "ocslam/estimators/state_health.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/replay/replay_engine.h"

namespace ocslam::replay {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Throws std::invalid_argument for a guess name that is neither dead-reckoning nor an estimator.
void validateGuessNames(const batch::MapOptions& o) {
  const auto& names = registry::estimatorNames();
  std::vector<std::string> guesses = o.init_fallbacks;
  if (o.init == batch::Initialization::kFilter) guesses.push_back(o.init_estimator);
  for (const std::string& g : guesses)
    if (g != "dead-reckoning" && std::find(names.begin(), names.end(), g) == names.end())
      throw std::invalid_argument("batch MAP: unknown initial guess '" + g +
                                  "' (dead-reckoning or an estimator name)");
}

}  // namespace

batch::MapInitialGuess filterInitialGuess(const core::Recording& recording,
                                          const std::string& name) {
  const auto estimator = registry::makeEstimator(name, estimators::EstimatorOptions{});
  ReplayOptions replay_options;
  const int last_step = static_cast<int>(recording.steps.size()) - 1;
  std::string failure;
  replay_options.on_step = [&](int step, const estimators::SlamState& state) {
    if (!failure.empty()) return;
    const int interval = estimators::EstimatorOptions{}.health_interval;
    const bool full = (interval > 0 && step % interval == 0) || step == last_step;
    if (const auto why = estimators::checkStateHealth(state, full))
      failure = name + " failed the state health check at step " + std::to_string(step) + " (" +
                *why + ")";
  };
  const ReplayResult run = replay(recording, *estimator, replay_options);
  batch::MapInitialGuess guess;
  guess.poses.reserve(run.trajectory.size());
  for (const StepEstimate& s : run.trajectory) guess.poses.push_back(s.x);
  for (const auto& [id, m] : run.final_map) guess.landmarks[id] = m.p;
  guess.problem = failure;
  return guess;
}

batch::MapResult solveMapFromGuesses(const core::Recording& recording,
                                     const batch::MapOptions& options) {
  validateGuessNames(options);
  const core::Recording rec = batch::firstSteps(recording, options.max_poses);
  batch::validateMapProblem(rec, options);
  // The requested guess first, then the fallbacks; the first usable one is solved from.
  std::vector<std::string> chain;
  chain.push_back(options.init == batch::Initialization::kFilter ? options.init_estimator
                                                                 : "dead-reckoning");
  for (const std::string& name : options.init_fallbacks)
    if (std::find(chain.begin(), chain.end(), name) == chain.end()) chain.push_back(name);
  std::vector<std::string> rejected;
  const Clock::time_point t0 = Clock::now();
  for (const std::string& name : chain) {
    const batch::MapInitialGuess guess =
        name == "dead-reckoning" ? batch::deadReckoningGuess(rec) : filterInitialGuess(rec, name);
    const std::string problem = batch::initialGuessProblem(guess);
    if (!problem.empty()) {
      rejected.push_back(name + ": " + problem);
      continue;
    }
    const double init_time = secondsSince(t0);
    batch::MapResult result = batch::solveMap(rec, guess, options);
    result.summary.init_time_s = init_time;
    result.summary.init = name;
    result.summary.init_rejected = rejected;
    return result;
  }
  std::string message = "batch MAP: no usable initial guess";
  for (const std::string& r : rejected) message += "; " + r;
  throw batch::InitialGuessError(message);
}

}  // namespace ocslam::replay
