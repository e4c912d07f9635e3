#pragma once
// ocslam-map --json: the solve's summary and, when the recording has truth, the reference's
// own error against it (docs/map.md, docs/outputs.md).

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "ocslam/batch/map_problem.h"
#include "ocslam/eval/reference_error.h"

namespace ocslam::output {

nlohmann::json referenceTruthErrorJson(const eval::ReferenceTruthError& e);

/// {"version", "input", "format", "poses", "landmarks", "solver", "init", "iterations",
///  "initial_cost", "final_cost", "normalised_chi2", "converged", "usable", "solve_time_s",
///  "truth_error": {...} or null}.
nlohmann::json mapJson(const std::string& input, const std::string& format_name,
                       const batch::MapResult& result,
                       const std::optional<eval::ReferenceTruthError>& truth_error);

/// The truth error as the comment lines of the reference file (no '#': the writer adds it).
std::string referenceTruthErrorComment(const eval::ReferenceTruthError& e);

}  // namespace ocslam::output
