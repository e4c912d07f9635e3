#pragma once
// `--plot DIR` of the apps: runs tools/plot_ocslam.py through a python3 that has matplotlib
// (docs/outputs.md).
// Policy: plots are an extra on top of the results, which are written first.
//   * no python3 with matplotlib (or the script not found): a note, exit status unchanged;
//   * the script ran and failed: an error message and kExitFailure (1), since the user asked
//     for plots and did not get them; the results written before stay.

#include <cstdlib>
#include <string>
#include <vector>

namespace ocslam::app {

/// The folder holding plot_ocslam.py: $OCSLAM_TOOLS_DIR, else the source tree's tools/ that
/// the apps are compiled with (OCSLAM_TOOLS_DIR definition), else "tools".
inline std::string toolsDir() {
  const char* env = std::getenv("OCSLAM_TOOLS_DIR");
  if (env && *env) return env;
#ifdef OCSLAM_TOOLS_DIR
  return OCSLAM_TOOLS_DIR;
#else
  return "tools";
#endif
}

/// The first of $OCSLAM_PYTHON, python3 (PATH), /usr/bin/python3 that imports matplotlib;
/// empty if none does (looked up once per process).
std::string plotPython();

/// Runs `<plotPython()> <tools_dir>/plot_ocslam.py args...` and returns kExitOk (plotted, or
/// skipped with a note) or kExitFailure (the script failed), per the policy above.
int runPlotScript(const std::string& tools_dir, const std::vector<std::string>& args);

/// From a signal handler (async-signal-safe): passes `sig` to a running plot script and waits
/// for it, so that it removes its unfinished figure before the app exits. No-op otherwise.
void stopPlotScript(int sig);

}  // namespace ocslam::app
