#pragma once
// Reading a JSON result file (ocslam-table): parse errors become core::InputError with the
// line of the offending byte.

#include <nlohmann/json.hpp>
#include <string>

namespace ocslam::io {

/// Parses `path` as JSON; throws core::InputError ("file:line: expected JSON (...)") when it cannot
/// be read or parsed.
nlohmann::json loadJsonFile(const std::string& path);

}  // namespace ocslam::io
