// Nothing lost, nothing half-written (docs/reliability.md): an interrupted run (SIGINT, SIGTERM)
// exits non-zero after saying so and leaves no partial or temporary file, also when the signal
// arrives while an output is open or while the plot script runs.
// This file holds the unit-tier cases (tests/README.md); the topic's other tiers are in
// signals_app_test.cpp.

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
}  // namespace

}  // namespace ocslam
