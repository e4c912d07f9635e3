// Nothing lost, nothing half-written (docs/reliability.md): an interrupted run (SIGINT, SIGTERM)
// exits non-zero after saying so and leaves no partial or temporary file, also when the signal
// arrives while an output is open; and the same inputs and seed give byte-identical outputs.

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
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "ocslam/app/app_main.h"
#include "ocslam/io/atomic_file.h"
#include "ocslam/io/corner_log.h"
#include "ocslam/sim/simulator.h"
#include "test_support.h"

namespace ocslam {
namespace {

namespace fs = std::filesystem;
using testing::appPath;
using testing::readFile;
using testing::run;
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
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!fs::exists(pid_file) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(fs::exists(pid_file)) << "the plot script never started";
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the pid is written
  const pid_t script = std::stoi(readFile(pid_file));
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

// ---- determinism --------------------------------------------------------------------------

/// Removes every "cpu_time_s" (and Monte-Carlo's timing and thread fields) recursively.
void eraseTimings(nlohmann::json& j) {
  if (j.is_object()) {
    for (const char* key : {"cpu_time_s", "cpu_time_per_run_s", "wall_time_s", "threads"})
      j.erase(key);
    for (auto& [key, value] : j.items()) eraseTimings(value);
  } else if (j.is_array()) {
    for (auto& value : j) eraseTimings(value);
  }
}

/// The text without the lines that hold a "cpu_time_s" field (JSON written with one key a line).
std::string withoutCpuTimeLines(const std::string& text) {
  std::string out;
  std::size_t b = 0;
  while (b < text.size()) {
    std::size_t e = text.find('\n', b);
    e = e == std::string::npos ? text.size() : e + 1;
    const std::string line = text.substr(b, e - b);
    if (line.find("\"cpu_time_s\"") == std::string::npos) out += line;
    b = e;
  }
  return out;
}

/// The files of `dir` and their bytes.
std::map<std::string, std::string> contents(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(dir))
    files[e.path().filename().string()] = readFile(e.path().string());
  return files;
}

TEST(Determinism, ReplayGivesByteIdenticalJsonAndCsvAcrossRuns) {
  TempDir dir;
  sim::CircleScenario sc;
  sc.loops = 1;
  const std::string in = dir / "circle.clog";
  io::writeCornerLog(sim::simulate(sc, 11), in);
  for (const char* name : {"a", "b"}) {
    const auto r = run(appPath("ocslam-replay") + " -q --input " + in + " --filters all --json " +
                       (dir / (std::string(name) + ".json")) + " --out-dir " +
                       (dir / (std::string(name) + "-csv")));
    ASSERT_EQ(r.status, 0) << r.output;
  }
  const std::string a = readFile(dir / "a.json"), b = readFile(dir / "b.json");
  ASSERT_EQ(nlohmann::json::parse(a)["filters"].size(), 7u);
  // Byte for byte, except the lines with a CPU time.
  EXPECT_EQ(withoutCpuTimeLines(a), withoutCpuTimeLines(b));
  EXPECT_NE(withoutCpuTimeLines(a).find("robot_pose_nees"), std::string::npos);
  const auto ca = contents(dir / "a-csv"), cb = contents(dir / "b-csv");
  EXPECT_EQ(ca.size(), 15u);  // 7 trajectories, 7 final maps, the reference map
  EXPECT_TRUE(ca == cb) << "the per-step CSVs differ between two identical runs";
}

TEST(Determinism, ReplayOfARealDatasetExcerptIsRepeatable) {
  const std::string graph = testing::datasetsDir() + "/victoria_park_isam/victoria_park.txt";
  if (!fs::exists(graph)) GTEST_SKIP() << graph << " is absent";
  TempDir dir;
  for (const char* name : {"a", "b"}) {
    const auto r = run(appPath("ocslam-replay") + " -q --input " + graph +
                       " --max-poses 400 --filters std-ekf,oc-ukf --json " +
                       (dir / (std::string(name) + ".json")) + " --out-dir " +
                       (dir / (std::string(name) + "-csv")));
    ASSERT_EQ(r.status, 0) << r.output;
  }
  EXPECT_EQ(withoutCpuTimeLines(readFile(dir / "a.json")),
            withoutCpuTimeLines(readFile(dir / "b.json")));
  EXPECT_TRUE(contents(dir / "a-csv") == contents(dir / "b-csv"));
}

TEST(Determinism, MonteCarloCurvesAreByteIdenticalForAnySeedRepeatAndThreadCount) {
  TempDir dir;
  std::map<std::string, std::string> first;
  std::string first_json;
  int k = 0;
  for (const char* threads : {"1", "2", "8", "2"}) {
    SCOPED_TRACE(threads);
    const std::string tag = "run" + std::to_string(k++);
    const std::string csv = dir / (tag + "-csv"), json = dir / (tag + ".json");
    const auto r = run(appPath("ocslam-montecarlo") +
                       " -q --scenario table1 --loops 1 --runs 4 --seed 9 "
                       "--filters std-ekf,oc-ukf --threads " +
                       threads + " --json " + json + " --out-dir " + csv);
    ASSERT_EQ(r.status, 0) << r.output;
    auto j = nlohmann::json::parse(readFile(json));
    eraseTimings(j);
    const auto files = contents(csv);
    if (first.empty()) {
      first = files;
      first_json = j.dump();
      EXPECT_EQ(first.size(), 4u);  // curves and per-run records of each estimator
    } else {
      EXPECT_TRUE(files == first) << "curves differ";
      EXPECT_EQ(j.dump(), first_json);
    }
  }
}

}  // namespace
}  // namespace ocslam
