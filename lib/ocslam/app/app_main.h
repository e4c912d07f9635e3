#pragma once
// What every ocslam executable does around its work: exit statuses (0 ok, 1 environment or
// output failure, 2 bad input or bad usage, 3 internal error; docs/cli.md), SIGINT/SIGTERM/SIGHUP
// handling that removes any half-written output and says so, and the --help text convention.

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace ocslam::app {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;     ///< bad options or bad input (same as core::kExitBadInput)
constexpr int kExitInternal = 3;  ///< an internal invariant failed (std::logic_error): a bug

/// Thrown for bad command-line usage; runMain prints it with a hint to --help.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Sets the heap policy (core/heap_policy.h), installs the signal handlers, runs `body` and maps
/// exceptions to exit statuses:
/// core::InputError, UsageError, std::invalid_argument and Boost.Program_options errors -> 2
/// with the message; any other std::logic_error (a broken invariant: a bug) -> 3, said to be an
/// internal error; anything else (std::runtime_error: files, devices, the solver) -> 1.
int runMain(const std::string& app_name, const std::function<int()>& body);

/// Logs "wrote PATH" (info, stderr) for each output of a committed io::OutputBatch.
void logWritten(const std::vector<std::string>& paths);

}  // namespace ocslam::app
