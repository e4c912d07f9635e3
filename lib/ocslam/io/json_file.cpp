#include "ocslam/io/json_file.h"

#include <algorithm>
#include <fstream>
#include <iterator>

#include "ocslam/core/input_error.h"
#include "ocslam/io/atomic_file.h"
#include "ocslam/io/input_file.h"

namespace ocslam::io {
namespace {

/// nlohmann's message without its "[json.exception.x.n]" prefix, cut to `max_chars` (a hostile
/// file's 100 MB number is not echoed whole).
std::string shortMessage(const std::string& what, std::size_t max_chars = 160) {
  std::string m = what;
  if (!m.empty() && m.front() == '[') {
    const auto close = m.find("] ");
    if (close != std::string::npos) m = m.substr(close + 2);
  }
  if (m.size() > max_chars) m = m.substr(0, max_chars) + "...";
  return m;
}

/// Throws when arrays and objects nest deeper than kMaxJsonDepth, naming the line of the first
/// bracket too deep (brackets inside strings do not count).
void checkDepth(const std::string& path, const std::string& text) {
  int depth = 0, line = 1;
  bool in_string = false, escaped = false;
  for (char c : text) {
    if (c == '\n') ++line;
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth)
        throw core::InputError(
            path, line,
            "expected JSON nested at most " + std::to_string(kMaxJsonDepth) + " levels deep");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

}  // namespace

nlohmann::json loadJsonFile(const std::string& path, std::size_t max_bytes) {
  requireRegularFile(path);
  registerInputPath(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::InputError(path, 0, "expected a readable JSON file");
  std::string text;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_bytes)
      throw core::InputError(path, 0,
                             "is larger than " + std::to_string(max_bytes) +
                                 " bytes (expected an ocslam result file)");
  }
  if (in.bad()) throw core::InputError(path, 0, "read error");
  checkDepth(path, text);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    const std::size_t at = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
    std::string what = e.what();
    const auto colon = what.rfind(": ");  // drop nlohmann's "[json.exception...] ... at line"
    if (colon != std::string::npos) what = what.substr(colon + 2);
    throw core::InputError(path, line, "expected JSON (" + shortMessage(what) + ")");
  } catch (const nlohmann::json::exception& e) {
    // out_of_range (a number like 1e400) and the like: no byte position is known.
    throw core::InputError(path, 0, "expected JSON (" + shortMessage(e.what()) + ")");
  }
}

}  // namespace ocslam::io
