#pragma once
// The library's errors say what is wrong in its own terms; the app layer, which parses the
// command line, names the flag that led there (docs/cli.md, "Values are checked where they are
// parsed").

#include <stdexcept>
#include <string>
#include <utility>

#include "ocslam/core/input_error.h"

namespace ocslam::app {

/// `e` with `hint` after its message, at the same file and line: "file:line: message" + hint.
core::InputError withHint(const core::InputError& e, const std::string& hint);

/// Runs `body`; a std::invalid_argument it throws (a value the library refuses) is rethrown with
/// `flag` in front, "FLAG: what" (runMain prints it after the app's name, exit status 2).
template <class Body>
auto namingFlag(const std::string& flag, Body&& body) -> decltype(body()) {
  try {
    return std::forward<Body>(body)();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(flag + ": " + e.what());
  }
}

}  // namespace ocslam::app
