#include "ocslam/app/plot.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <filesystem>
#include <iostream>

#include "ocslam/app/app_main.h"

extern char** environ;

namespace ocslam::app {
namespace {

std::atomic<pid_t> g_plot_pid{0};  // the running plot script, 0 if none

// Runs argv (searched in PATH); returns the exit status, or -1 if it could not be started.
int spawnAndWait(const std::vector<std::string>& args, bool quiet, bool track = false) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (quiet) {
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  }
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return -1;
  if (track) g_plot_pid.store(pid);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) {
      g_plot_pid.store(0);
      return -1;
    }
  g_plot_pid.store(0);
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

}  // namespace

std::string plotPython() {
  static const std::string found = [] {
    std::vector<std::string> candidates;
    if (const char* env = std::getenv("OCSLAM_PYTHON"); env && *env) candidates.push_back(env);
    candidates.push_back("python3");
    candidates.push_back("/usr/bin/python3");  // Debian's, where python3-matplotlib installs
    for (const std::string& py : candidates)
      if (spawnAndWait({py, "-c", "import matplotlib"}, true) == 0) return py;
    return std::string();
  }();
  return found;
}

int runPlotScript(const std::string& tools_dir, const std::vector<std::string>& args) {
  const std::string script = tools_dir + "/plot_ocslam.py";
  if (!std::filesystem::exists(script)) {
    std::cerr << "note: no plots: " << script << " not found (set OCSLAM_TOOLS_DIR)\n";
    return kExitOk;
  }
  const std::string python = plotPython();
  if (python.empty()) {
    std::cerr << "note: no plots: no python3 with matplotlib (tried $OCSLAM_PYTHON, python3, "
                 "/usr/bin/python3; Debian: apt-get install python3-matplotlib)\n";
    return kExitOk;
  }
  std::cout.flush();  // the table printed before the script's own lines
  std::cerr.flush();
  std::vector<std::string> cmd = {python, script};
  cmd.insert(cmd.end(), args.begin(), args.end());
  const int status = spawnAndWait(cmd, false, true);
  if (status != 0) {
    std::cerr << "plotting failed: " << script << " exited with status " << status << "\n";
    return kExitFailure;
  }
  return kExitOk;
}

void stopPlotScript(int sig) {
  const pid_t pid = g_plot_pid.load();
  if (pid <= 0) return;
  ::kill(pid, sig);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
}

}  // namespace ocslam::app
