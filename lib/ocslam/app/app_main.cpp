#include "ocslam/app/app_main.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <boost/program_options/errors.hpp>
#include <csignal>
#include <cstring>
#include <iostream>

#include "ocslam/app/plot.h"
#include "ocslam/core/heap_policy.h"
#include "ocslam/core/input_error.h"
#include "ocslam/io/atomic_file.h"

namespace ocslam::app {
namespace {

void say(const char* text) {
  [[maybe_unused]] ssize_t r = ::write(STDERR_FILENO, text, std::strlen(text));
}

// Async-signal-safe only: write(2), kill(2), waitpid(2), unlink(2), _exit(2).
void onSignal(int sig) {
  stopPlotScript(sig);  // it removes its own unfinished figure
  io::removeOpenTemporaries();
  say(sig == SIGINT   ? "\ninterrupted (SIGINT): "
      : sig == SIGHUP ? "\nhung up (SIGHUP): "
                      : "\nterminated (SIGTERM): ");
  // Say exactly what is on disk: nothing, or the outputs completed before the signal.
  if (io::committedOutputCount() == 0) {
    say("no output written\n");
  } else {
    say("these outputs were complete before it and are kept; nothing else was written:\n");
    io::writeCommittedOutputs(STDERR_FILENO);
  }
  ::_exit(128 + sig);
}

}  // namespace

void logWritten(const std::vector<std::string>& paths) {
  for (const std::string& p : paths) spdlog::info("wrote {}", p);
}

int runMain(const std::string& app_name, const std::function<int()>& body) {
  core::retainFreedMemory();
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::signal(SIGHUP, onSignal);
  try {
    return body();
  } catch (const core::InputError& e) {
    std::cerr << e.what() << "\n";
    return kExitUsage;
  } catch (const UsageError& e) {
    std::cerr << app_name << ": " << e.what() << " (see " << app_name << " --help)\n";
    return kExitUsage;
  } catch (const std::invalid_argument& e) {
    std::cerr << app_name << ": " << e.what() << "\n";
    return kExitUsage;
  } catch (const boost::program_options::error& e) {
    std::cerr << app_name << ": " << e.what() << " (see " << app_name << " --help)\n";
    return kExitUsage;
  } catch (const std::logic_error& e) {
    // A broken invariant inside ocslam, not the user's input: say so.
    std::cerr << app_name
              << ": internal error (please report it with the command line): " << e.what() << "\n";
    return kExitInternal;
  } catch (const std::exception& e) {
    std::cerr << app_name << ": " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace ocslam::app
