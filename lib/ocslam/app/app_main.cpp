#include "ocslam/app/app_main.h"

#include <unistd.h>

#include <boost/program_options/errors.hpp>
#include <csignal>
#include <cstring>
#include <iostream>

#include "ocslam/core/input_error.h"
#include "ocslam/io/atomic_file.h"

namespace ocslam::app {
namespace {

void onSignal(int sig) {
  const char* msg = sig == SIGINT   ? "\ninterrupted (SIGINT): no output written\n"
                    : sig == SIGHUP ? "\nhung up (SIGHUP): no output written\n"
                                    : "\nterminated (SIGTERM): no output written\n";
  [[maybe_unused]] ssize_t r = ::write(STDERR_FILENO, msg, std::strlen(msg));
  io::removeOpenTemporaries();
  ::_exit(128 + sig);
}

}  // namespace

int runMain(const std::string& app_name, const std::function<int()>& body) {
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
