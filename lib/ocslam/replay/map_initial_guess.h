#pragma once
// The batch MAP solve from a filter's initial guess: runs an estimator over the recording (the
// replay engine) for the guess, health-checks it, and falls back through the guesses
// MapOptions::init_fallbacks names (docs/map.md). It lives in replay, above batch, because the
// batch solver itself never runs a filter.

#include <string>

#include "ocslam/batch/map_problem.h"
#include "ocslam/core/recording.h"

namespace ocslam::replay {

/// Initial guess from a filter run (registry::makeEstimator(name) + replay()): the per-step
/// robot estimates and the final map. The run's state is health-checked after every step
/// (estimators::checkStateHealth; full check every health_interval steps and at the end): the
/// first failure, or a non-finite value, is reported in MapInitialGuess::problem. Throws
/// std::invalid_argument for an unknown name.
batch::MapInitialGuess filterInitialGuess(const core::Recording& recording,
                                          const std::string& name);

/// Solves the MAP problem from the initial guess options.init asks for ("dead-reckoning" or a
/// filter), falling back through options.init_fallbacks when a guess is unusable
/// (batch::InitialGuessError when none is usable). options.max_poses cuts the recording first.
batch::MapResult solveMapFromGuesses(const core::Recording& recording,
                                     const batch::MapOptions& options = {});

}  // namespace ocslam::replay
