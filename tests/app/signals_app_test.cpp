// Nothing lost, nothing half-written (docs/reliability.md): an interrupted run (SIGINT, SIGTERM)
// exits non-zero after saying so and leaves no partial or temporary file, also when the signal
// arrives while an output is open or while the plot script runs.
// This file holds the app-tier cases (tests/README.md); the topic's other tiers are in
// signals_test.cpp.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "ocslam/app/app_main.h"
#include "ocslam/io/atomic_file.h"
#include "signals_fixtures.h"
#include "test_support.h"
namespace ocslam {
namespace {

/// A child process whose stdout and stderr are read through pipes.
class Child {
 public:
  explicit Child(const std::vector<std::string>& argv) {
    int out[2], err[2];
    if (::pipe(out) != 0 || ::pipe(err) != 0) return;
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(out[1], STDOUT_FILENO);
      ::dup2(err[1], STDERR_FILENO);
      ::close(out[0]);
      ::close(err[0]);
      std::vector<char*> args;
      for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      ::execv(args[0], args.data());
      ::_exit(127);
    }
    ::close(out[1]);
    ::close(err[1]);
    out_ = out[0];
    err_ = err[0];
  }
  ~Child() {
    if (pid_ > 0 && status_ < 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    if (out_ >= 0) ::close(out_);
    if (err_ >= 0) ::close(err_);
  }

  pid_t pid() const { return pid_; }
  const std::string& out() const { return out_text_; }
  const std::string& err() const { return err_text_; }

  /// Reads output until stdout contains `text` or `seconds` pass; true if it appeared.
  bool waitForOutput(const std::string& text, double seconds) {
    const auto end = clock::now() + std::chrono::duration<double>(seconds);
    while (out_text_.find(text) == std::string::npos) {
      if (clock::now() > end || !pump(50)) return out_text_.find(text) != std::string::npos;
    }
    return true;
  }

  /// Waits until stderr (the logs) contains `text` (false after `seconds` or at EOF).
  bool waitForLog(const std::string& text, double seconds) {
    const auto end = clock::now() + std::chrono::duration<double>(seconds);
    while (err_text_.find(text) == std::string::npos) {
      if (clock::now() > end || !pump(50)) return err_text_.find(text) != std::string::npos;
    }
    return true;
  }

  /// Waits for the exit (SIGKILL after `seconds`); returns the wait status, -1 if it was killed.
  int wait(double seconds) {
    const auto end = clock::now() + std::chrono::duration<double>(seconds);
    while (true) {
      pump(20);
      int st = 0;
      if (::waitpid(pid_, &st, WNOHANG) == pid_) {
        while (pump(0)) {
        }
        status_ = st;
        return st;
      }
      if (clock::now() > end) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, nullptr, 0);
        status_ = 0;
        return -1;
      }
    }
  }

 private:
  using clock = std::chrono::steady_clock;

  /// Reads what is available on either pipe within `ms`; false once both are closed.
  bool pump(int ms) {
    pollfd fds[2] = {{out_, POLLIN, 0}, {err_, POLLIN, 0}};
    if (out_ < 0 && err_ < 0) return false;
    if (::poll(fds, 2, ms) <= 0) return true;
    bool open = false;
    for (int i = 0; i < 2; ++i) {
      int& fd = i == 0 ? out_ : err_;
      if (fd < 0) continue;
      if (fds[i].revents & (POLLIN | POLLHUP)) {
        char buf[4096];
        const ssize_t n = ::read(fd, buf, sizeof buf);
        if (n > 0) {
          (i == 0 ? out_text_ : err_text_).append(buf, static_cast<std::size_t>(n));
        } else {
          ::close(fd);
          fd = -1;
          continue;
        }
      }
      open = true;
    }
    return open;
  }

  pid_t pid_ = -1;
  int out_ = -1, err_ = -1;
  int status_ = -1;
  std::string out_text_, err_text_;
};

/// The number of threads of process `pid` (its /proc/<pid>/task entries; 0 when it is gone).
std::size_t threadCount(pid_t pid) {
  std::error_code ec;
  std::size_t n = 0;
  for (fs::directory_iterator it("/proc/" + std::to_string(pid) + "/task", ec), end;
       !ec && it != end; it.increment(ec))
    ++n;
  return n;
}

void expectInterruptedMonteCarloLeavesNothing(int sig, const char* said) {
  TempDir dir;
  // Many seconds of work without the signal (1000 runs of the Table I scenario); the signal comes
  // as soon as the study has started.
  Child child({appPath("ocslam-montecarlo"), "--scenario", "table1", "--runs", "1000", "--seed",
               "3", "--threads", "2", "--filters", "std-ekf,oc-ekf", "--json", dir / "mc.json",
               "--out-dir", dir / "curves"});
  ASSERT_GT(child.pid(), 0);
  ASSERT_TRUE(child.waitForLog("runs, seed", 30)) << child.out() << child.err();  // stderr
  // The study is under way once its second thread exists (replay::runMonteCarlo starts the
  // pool, then runs on the main thread too): the signal arrives mid-study.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (threadCount(child.pid()) < 2 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_GE(threadCount(child.pid()), 2u) << "the study's second thread never started";
  ASSERT_EQ(::kill(child.pid(), sig), 0);
  const int st = child.wait(20);
  ASSERT_NE(st, -1) << "still running 20 s after the signal";
  ASSERT_TRUE(WIFEXITED(st)) << "ended by a signal, not by the handler";
  EXPECT_EQ(WEXITSTATUS(st), 128 + sig);
  EXPECT_NE(child.err().find(said), std::string::npos) << child.err();
  EXPECT_NE(child.err().find("no output written"), std::string::npos) << child.err();
  // The CSV folder was created up front; nothing is in it, and no JSON or temporary anywhere.
  EXPECT_EQ(entries(dir.path()), std::vector<std::string>{"curves"});
}

TEST(Interrupt, SigintStopsAMonteCarloStudyAndLeavesNoFile) {
  expectInterruptedMonteCarloLeavesNothing(SIGINT, "interrupted (SIGINT)");
}

TEST(Interrupt, SigtermStopsAMonteCarloStudyAndLeavesNoFile) {
  expectInterruptedMonteCarloLeavesNothing(SIGTERM, "terminated (SIGTERM)");
}

/// True if a thread of `pid` is blocked waiting for a child (wait channel do_wait), or if the
/// kernel shows no wait channels (all "0"), where nothing better can be known.
bool waitsForAChild(pid_t pid) {
  bool shown = false;
  std::error_code ec;
  for (const auto& task : fs::directory_iterator("/proc/" + std::to_string(pid) + "/task", ec)) {
    const std::string wchan = readFile((task.path() / "wchan").string());
    if (wchan == "do_wait") return true;
    shown = shown || (!wchan.empty() && wchan != "0");
  }
  return !ec && !shown;
}

// A signal while the plot script runs (after the results are committed): the app stops the
// script, which removes its unfinished figure, and lists the results it kept. The "python" here
// is a stand-in that records its pid and sleeps, so the signal is certain to arrive mid-plot.
TEST(Interrupt, ASignalDuringThePlotsKeepsTheResultsAndStopsTheScript) {
  TempDir dir;
  const std::string fake = dir / "fake-python.sh", pid_file = dir / "plot.pid";
  testing::writeFile(
      fake, "#!/bin/sh\n[ \"$1\" = -c ] && exit 0\necho $$ > " + pid_file + "\nexec sleep 60\n");
  fs::permissions(fake, fs::perms::owner_all);
  const std::string out = dir / "out";
  fs::create_directories(out);
  ::setenv("OCSLAM_PYTHON", fake.c_str(), 1);
  Child child({appPath("ocslam-replay"), "--input", testing::sourceDir() + "/data/indoor.clog",
               "--max-poses", "200", "--filters", "std-ekf,oc-ukf", "--json", out + "/r.json",
               "--plot", out + "/plots"});
  ::unsetenv("OCSLAM_PYTHON");
  ASSERT_GT(child.pid(), 0);
  // The shell creates the file before it writes "$$\n" into it: wait for the whole line.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::string pid_line;
  while (std::chrono::steady_clock::now() < deadline) {
    if (fs::exists(pid_file)) pid_line = readFile(pid_file);
    if (!pid_line.empty() && pid_line.back() == '\n') break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_FALSE(pid_line.empty() || pid_line.back() != '\n')
      << "the plot script never wrote its pid: '" << pid_line << "'";
  const pid_t script = std::stoi(pid_line);
  ASSERT_GT(script, 1);
  // Mid-plot means the stand-in has become sleep and sleeps (state S, its exec complete) and the
  // app waits for it (a thread of it blocked in waitpid, kernel wait channel do_wait).
  bool mid_plot = false;
  while (!mid_plot && std::chrono::steady_clock::now() < deadline) {
    const std::string proc = "/proc/" + std::to_string(script);
    const std::string stat = readFile(proc + "/stat");  // "pid (comm) state ..."
    const std::size_t paren = stat.rfind(") ");
    mid_plot = readFile(proc + "/comm") == "sleep\n" && paren != std::string::npos &&
               stat.compare(paren + 2, 1, "S") == 0 && waitsForAChild(child.pid());
    if (!mid_plot) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(mid_plot) << "the stand-in never slept under a waiting app";
  ASSERT_EQ(::kill(child.pid(), SIGINT), 0);
  const int st = child.wait(20);
  ASSERT_NE(st, -1);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 128 + SIGINT);
  EXPECT_NE(child.err().find("complete before it and are kept"), std::string::npos) << child.err();
  EXPECT_NE(child.err().find(out + "/r.json\n"), std::string::npos) << child.err();
  EXPECT_NE(child.err().find(out + "/plots/std-ekf.csv"), std::string::npos) << child.err();
  EXPECT_NE(::kill(script, 0), 0) << "the plot script is still running";
  fs::remove(pid_file);
  fs::remove(fake);
  for (const std::string& e : entries(dir.path()))
    EXPECT_EQ(e.find(".tmp"), std::string::npos) << e;
  EXPECT_TRUE(fs::exists(out + "/r.json"));
}
}  // namespace

}  // namespace ocslam
