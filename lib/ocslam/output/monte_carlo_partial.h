#pragma once
// Partial Monte-Carlo results (docs/sharding.md): `ocslam-montecarlo --shard K/N --partial
// OUT` writes the sufficient statistics of its slice of runs; mergePartials combines any set
// of partials whose run ranges are disjoint and cover the study into the MonteCarloResult of
// one unsharded run. The per-step sums are exact (eval::ExactSum) and written with
// round-trip precision, so every metric, curve and counter of the merge equals the unsharded
// study's bit for bit; only the measured CPU and wall times differ (sums of the shards').

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ocslam/replay/monte_carlo.h"

namespace ocslam::output {

/// The partial-result JSON of `result` (the runs [result.first_run, + result.runs)).
/// `study` identifies the whole study (scenario, total runs, seeds, estimators, options:
/// partials merge only when their studies are equal); `title` is the table's title.
nlohmann::json partialJson(const nlohmann::json& study, const std::string& title,
                           const replay::Shard& shard, const replay::MonteCarloResult& result,
                           int threads);

/// True if `j` is a partial result (its "format" is keys::kPartialFormat), not a result.
bool isPartialResult(const nlohmann::json& j);

/// Writes a partial result (compact JSON and a newline), atomically.
void writePartial(const std::string& path, const nlohmann::json& partial);

struct MergedStudy {
  nlohmann::json study;
  std::string title;
  replay::MonteCarloResult result;
  int partials = 0;
  int threads = 0;  ///< the most any partial used
};

/// Loads and merges partial results. Throws core::InputError (file: what was expected) for a
/// file that is not a partial, partials of different studies, overlapping run ranges, or runs
/// of the study that no partial covers.
MergedStudy mergePartials(const std::vector<std::string>& paths);

}  // namespace ocslam::output
