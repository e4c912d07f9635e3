#pragma once
// A Monte-Carlo accumulator's sufficient statistics as JSON, and back (docs/sharding.md): the
// "accumulator" objects of a partial result (output/monte_carlo_partial.h).
//
//   {"runs": R, "steps": N, "sums": {"position_sq": [N sums], "heading_sq", "pose_nees",
//    "landmark_sq", "landmark_nees", "position_var", "heading_var"}, "landmark_runs": [N counts]}
//
// A sum is its ExactSum partials [p1, p2, ...] (exact, round-trip precision), or
// {"partials": [...], "special": "inf" | "-inf" | "nan"} for one that met a non-finite value.

#include <nlohmann/json.hpp>

#include "ocslam/eval/truth_metrics.h"

namespace ocslam::output {

nlohmann::json accumulatorJson(const eval::MonteCarloAccumulator& accumulator);

/// Reads accumulatorJson's object; throws std::invalid_argument naming the bad field
/// ("sums.pose_nees[3]: expected ...").
eval::MonteCarloAccumulator accumulatorFromJson(const nlohmann::json& j);

}  // namespace ocslam::output
