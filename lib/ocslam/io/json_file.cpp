#include "ocslam/io/json_file.h"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "ocslam/core/input_error.h"

namespace ocslam::io {

nlohmann::json loadJsonFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::InputError(path, 0, "expected a readable JSON file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    const std::size_t at = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
    std::string what = e.what();
    const auto colon = what.rfind(": ");  // drop nlohmann's "[json.exception...] ... at line"
    if (colon != std::string::npos) what = what.substr(colon + 2);
    throw core::InputError(path, line, "expected JSON (" + what + ")");
  }
}

}  // namespace ocslam::io
