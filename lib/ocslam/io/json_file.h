#pragma once
// Reading a JSON file ocslam wrote (results, partials): every problem becomes a
// core::InputError naming the file (and the line of the offending byte when nlohmann reports
// one), with nlohmann's message cut short; the file must be a regular file of bounded size.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>

namespace ocslam::io {

/// Largest JSON input read by default (a 50-run study with per-step curves is a few MB).
inline constexpr std::size_t kMaxJsonBytes = std::size_t{256} << 20;

/// Deepest nesting of arrays and objects read (ocslam's files nest at most 7 deep; a deeper
/// file would overflow the stack of the recursive copies and comparisons of nlohmann::json).
inline constexpr int kMaxJsonDepth = 64;

/// Parses `path` as JSON; throws core::InputError ("file:line: expected JSON (...)") when it
/// cannot be read or parsed, is not a regular file, is larger than max_bytes, or nests deeper
/// than kMaxJsonDepth. Registers it
/// as an input (no output may replace it).
nlohmann::json loadJsonFile(const std::string& path, std::size_t max_bytes = kMaxJsonBytes);

}  // namespace ocslam::io
