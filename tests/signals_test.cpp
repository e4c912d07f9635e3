// Nothing lost, nothing half-written (docs/reliability.md): an interrupted run (SIGINT, SIGTERM)
// exits non-zero after saying so and leaves no partial or temporary file, also when the signal
// arrives while an output is open or while the plot script runs.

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
#include "test_support.h"

namespace ocslam {
namespace {

namespace fs = std::filesystem;
using testing::appPath;
using testing::readFile;
using testing::TempDir;

std::vector<std::string> entries(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    names.push_back(fs::relative(e.path(), dir).string());
  std::sort(names.begin(), names.end());
  return names;
}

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

void expectInterruptedMonteCarloLeavesNothing(int sig, const char* said) {
  TempDir dir;
  // Many seconds of work without the signal (1000 runs of the Table I scenario); the signal comes
  // as soon as the study has started.
  Child child({appPath("ocslam-montecarlo"), "--scenario", "table1", "--runs", "1000", "--seed",
               "3", "--threads", "2", "--filters", "std-ekf,oc-ekf", "--json", dir / "mc.json",
               "--out-dir", dir / "curves"});
  ASSERT_GT(child.pid(), 0);
  ASSERT_TRUE(child.waitForLog("runs, seed", 30)) << child.out() << child.err();  // stderr
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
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

// The signal arrives while an output is half written: the handler removes the temporary.
/// Runs `body` as an app (app::runMain, its signal handling included) in a forked child whose
/// stderr goes to `err`, and returns the child's exit status (-1 if it did not exit).
int exitStatusOfAppInAChild(const std::string& err, const std::function<int()>& body) {
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    const int fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, STDERR_FILENO);
    io::forgetCommittedOutputs();  // this test process wrote files before the fork
    const int code = app::runMain("signals-test", body);
    ::_exit(code == 0 ? 99 : code);
  }
  int st = 0;
  if (::waitpid(pid, &st, 0) != pid || !WIFEXITED(st)) return -1;
  return WEXITSTATUS(st);
}

TEST(Interrupt, ASignalWhileAnOutputIsOpenRemovesItsTemporary) {
  for (const int sig : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(sig);
    TempDir dir;
    const std::string out = dir / "result.json", err = dir / "stderr.txt";
    const int status = exitStatusOfAppInAChild(err, [&]() -> int {
      io::AtomicFile file(out);
      file.stream() << std::string(100000, 'x');
      file.stream().flush();
      ::raise(sig);  // the handler exits; the lines below never run
      file.commit();
      return 0;
    });
    EXPECT_EQ(status, 128 + sig);
    EXPECT_EQ(entries(dir.path()), std::vector<std::string>{"stderr.txt"});
    EXPECT_NE(readFile(err).find("no output written"), std::string::npos);
  }
}

// The outputs of one command appear together: a signal before OutputBatch::commit() leaves none
// of them; a signal after it keeps them all, and the message lists exactly those.
TEST(Interrupt, AnOutputBatchCommitsTogetherAndTheMessageListsWhatIsKept) {
  for (const bool commit_first : {false, true}) {
    SCOPED_TRACE(commit_first ? "signal after the commit" : "signal before the commit");
    TempDir dir;
    const std::string err = dir / "stderr.txt";
    const std::vector<std::string> outs = {dir / "a.json", dir / "b.csv", dir / "c.csv"};
    const int status = exitStatusOfAppInAChild(err, [&]() -> int {
      io::OutputBatch batch;
      for (const std::string& o : outs) io::writeFileAtomically(o, "complete\n");
      if (commit_first) batch.commit();
      ::raise(SIGTERM);
      return 0;
    });
    EXPECT_EQ(status, 128 + SIGTERM);
    const std::string said = readFile(err);
    if (!commit_first) {
      EXPECT_EQ(entries(dir.path()), std::vector<std::string>{"stderr.txt"});
      EXPECT_NE(said.find("no output written"), std::string::npos) << said;
      continue;
    }
    EXPECT_EQ(entries(dir.path()),
              (std::vector<std::string>{"a.json", "b.csv", "c.csv", "stderr.txt"}));
    EXPECT_EQ(said.find("no output written"), std::string::npos) << said;
    EXPECT_NE(said.find("complete before it and are kept"), std::string::npos) << said;
    for (const std::string& o : outs) {
      EXPECT_NE(said.find("  " + o + "\n"), std::string::npos) << o << " not listed: " << said;
      EXPECT_EQ(readFile(o), "complete\n");
    }
  }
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
