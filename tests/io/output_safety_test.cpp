// Outputs and inputs at the file-system level (docs/reliability.md): AtomicFile never replaces a
// device, FIFO or input, never follows a planted symlink, handles names of maximal length and
// commits a batch of outputs together; inputs that are not regular files are refused with the
// path named, and JSON inputs are bounded and named in every error.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <sstream>
#include <string>
#include <thread>

#include "ocslam/core/input_error.h"
#include "ocslam/io/atomic_file.h"
#include "ocslam/io/input_file.h"
#include "ocslam/io/json_file.h"
#include "ocslam/io/line_reader.h"

namespace fs = std::filesystem;
using namespace ocslam;

namespace {

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("ocslam-output-safety-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

/// Files in `d` other than the ones named.
int strayFiles(const fs::path& d, std::initializer_list<std::string> expected) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(d)) {
    bool known = false;
    for (const std::string& x : expected) known = known || e.path().filename() == x;
    if (!known) ++n;
  }
  return n;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(AtomicOutput, RegularFileIsReplacedAndNoTemporaryIsLeft) {
  const fs::path d = freshDir("regular");
  writeText(d / "out.json", "old");
  io::writeFileAtomically((d / "out.json").string(), "new");
  EXPECT_EQ(readAll(d / "out.json"), "new");
  EXPECT_EQ(strayFiles(d, {"out.json"}), 0);
}

TEST(AtomicOutput, UncommittedOutputLeavesNothing) {
  const fs::path d = freshDir("uncommitted");
  {
    io::AtomicFile f((d / "out.json").string());
    f.stream() << "partial";
  }
  EXPECT_FALSE(fs::exists(d / "out.json"));
  EXPECT_EQ(strayFiles(d, {}), 0);
}

TEST(AtomicOutput, DevicesAreWrittenInPlaceNeverReplaced) {
  io::writeFileAtomically("/dev/null", "discarded");
  struct stat st {};
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode)) << "/dev/null must stay a character device";
  if (fs::exists("/dev/full")) {
    const std::string e = errorOf([] { io::writeFileAtomically("/dev/full", "x"); });
    EXPECT_NE(e.find("/dev/full: write error"), std::string::npos) << e;
    ASSERT_EQ(::stat("/dev/full", &st), 0);
    EXPECT_TRUE(S_ISCHR(st.st_mode));
  }
}

TEST(AtomicOutput, FifoWithoutReaderIsRefusedAndWithReaderIsWrittenInPlace) {
  const fs::path d = freshDir("fifo");
  const fs::path fifo = d / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string e = errorOf([&] { io::writeFileAtomically(fifo.string(), "x"); });
  EXPECT_NE(e.find("a FIFO nobody reads"), std::string::npos) << e;

  // The reader thread's open() blocks until a writer comes, so the only sign that it has begun is
  // that a writer's open stops failing with "a FIFO nobody reads": retry on exactly that error
  // until it goes, with a deadline a slow machine cannot reach.
  auto reader = std::async(std::launch::async, [&] { return readAll(fifo); });
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::string last_error;
  bool written = false;
  while (!written && std::chrono::steady_clock::now() < deadline) {
    last_error = errorOf([&] { io::writeFileAtomically(fifo.string(), "through the pipe"); });
    written = last_error.empty();
    if (!written && last_error.find("a FIFO nobody reads") == std::string::npos) break;
    if (!written) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (!written) {
    // Release the reader (an O_RDWR open of a FIFO never blocks) so that the test ends.
    const int fd = ::open(fifo.c_str(), O_RDWR);
    if (fd >= 0) ::close(fd);
  }
  ASSERT_TRUE(written) << last_error;
  EXPECT_EQ(reader.get(), "through the pipe");
  struct stat st {};
  ASSERT_EQ(::stat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  EXPECT_EQ(strayFiles(d, {"pipe"}), 0);
}

TEST(AtomicOutput, SocketsAndDirectoriesAreRefused) {
  const fs::path d = freshDir("socket");
  const fs::path sock = d / "s";
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", sock.c_str());
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  EXPECT_NE(errorOf([&] { io::writeFileAtomically(sock.string(), "x"); }).find("socket"),
            std::string::npos);
  ::close(fd);
  EXPECT_NE(errorOf([&] { io::writeFileAtomically(d.string(), "x"); }).find("is a directory"),
            std::string::npos);
  EXPECT_TRUE(fs::is_directory(d));
}

TEST(AtomicOutput, SymlinkOutputKeepsTheLinkAndReplacesItsTarget) {
  const fs::path d = freshDir("symlink");
  writeText(d / "target.json", "old");
  fs::create_symlink("target.json", d / "link.json");
  io::writeFileAtomically((d / "link.json").string(), "new");
  EXPECT_TRUE(fs::is_symlink(d / "link.json"));
  EXPECT_EQ(readAll(d / "target.json"), "new");
  EXPECT_EQ(strayFiles(d, {"target.json", "link.json"}), 0);
}

TEST(AtomicOutput, PlantedTemporaryNamesAreNeverFollowed) {
  // Plant symlinks under every name of the temporary pattern this process could pick first: the
  // writer must skip them (O_EXCL | O_NOFOLLOW) and never write through them.
  const fs::path d = freshDir("planted");
  writeText(d / "victim", "untouched");
  for (int n = 0; n < 200; ++n)
    fs::create_symlink(d / "victim", d / (".ocslam-" + std::to_string(::getpid()) + "-" +
                                          std::to_string(n) + ".tmp"));
  io::writeFileAtomically((d / "out.json").string(), "result");
  EXPECT_EQ(readAll(d / "victim"), "untouched");
  EXPECT_EQ(readAll(d / "out.json"), "result");
}

TEST(AtomicOutput, OutputNamesOfMaximalLengthWork) {
  const fs::path d = freshDir("long");
  const std::string name(255, 'a');
  io::writeFileAtomically((d / name).string(), "long name");
  EXPECT_EQ(readAll(d / name), "long name");
  EXPECT_EQ(strayFiles(d, {name}), 0);
}

TEST(AtomicOutput, RegisteredInputsAndTheFilesOfInputFoldersAreNeverOverwritten) {
  const fs::path d = freshDir("inputs");
  fs::create_directories(d / "dataset");
  writeText(d / "dataset" / "Robot1_Odometry.dat", "odometry");
  writeText(d / "read.txt", "1 2 3\n");
  io::registerInputPath((d / "dataset").string());
  EXPECT_NE(errorOf([&] {
              io::writeFileAtomically((d / "dataset" / "Robot1_Odometry.dat").string(), "x");
            }).find("refusing to overwrite an input file"),
            std::string::npos);
  EXPECT_EQ(readAll(d / "dataset" / "Robot1_Odometry.dat"), "odometry");
  // Any file a loader opens through LineReader counts as an input, by path or through a link.
  { io::LineReader reader((d / "read.txt").string()); }
  fs::create_symlink(d / "read.txt", d / "alias.txt");
  EXPECT_NE(errorOf([&] {
              io::writeFileAtomically((d / "alias.txt").string(), "x");
            }).find("refusing to overwrite an input file"),
            std::string::npos);
  EXPECT_EQ(readAll(d / "read.txt"), "1 2 3\n");
}

TEST(AtomicOutput, ABatchCommitsTogetherOrLeavesNothing) {
  const fs::path d = freshDir("batch");
  {
    io::OutputBatch batch;
    io::writeFileAtomically((d / "a.json").string(), "a");
    io::writeFileAtomically((d / "b.csv").string(), "b");
    EXPECT_FALSE(fs::exists(d / "a.json")) << "renamed before the batch commits";
  }
  EXPECT_EQ(strayFiles(d, {}), 0) << "an abandoned batch leaves its temporaries";
  {
    io::OutputBatch batch;
    io::writeFileAtomically((d / "a.json").string(), "a");
    io::writeFileAtomically((d / "b.csv").string(), "b");
    EXPECT_EQ(batch.commit().size(), 2u);
  }
  EXPECT_EQ(readAll(d / "a.json"), "a");
  EXPECT_EQ(readAll(d / "b.csv"), "b");
  EXPECT_EQ(strayFiles(d, {"a.json", "b.csv"}), 0);
}

TEST(InputFiles, NonRegularInputsAreRefusedWithThePathNamed) {
  const fs::path d = freshDir("input-kinds");
  const fs::path fifo = d / "pipe.clog";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // A FIFO without a writer must not block: the check happens before any open().
  const std::string e = errorOf([&] { io::LineReader reader(fifo.string()); });
  EXPECT_EQ(e.rfind(fifo.string() + ": is a FIFO", 0), 0u) << e;
  EXPECT_EQ(errorOf([] { io::requireRegularFile("/dev/zero"); }).rfind("/dev/zero: is a device", 0),
            0u);
  fs::create_symlink(d / "loop-b", d / "loop-a");
  fs::create_symlink(d / "loop-a", d / "loop-b");
  const std::string loop = errorOf([&] { io::inputKind((d / "loop-a").string()); });
  EXPECT_EQ(loop.rfind((d / "loop-a").string() + ": cannot examine the input", 0), 0u) << loop;
  const std::string missing = errorOf([&] { io::inputKind((d / "none").string()); });
  EXPECT_EQ(missing.rfind((d / "none").string() + ": cannot open the file for reading", 0), 0u);
}

TEST(JsonInputs, EveryErrorNamesTheFileAndIsShort) {
  const fs::path d = freshDir("json");
  writeText(d / "overflow.json", "{\"x\": 1e400}");
  const std::string e1 = errorOf([&] { io::loadJsonFile((d / "overflow.json").string()); });
  EXPECT_EQ(e1.rfind((d / "overflow.json").string() + ": expected JSON", 0), 0u) << e1;

  writeText(d / "digits.json", "{\"x\": 1" + std::string(100000, '0') + "e999999}");
  const std::string e2 = errorOf([&] { io::loadJsonFile((d / "digits.json").string()); });
  EXPECT_EQ(e2.rfind((d / "digits.json").string() + ":", 0), 0u) << e2.substr(0, 200);
  EXPECT_LT(e2.size(), 400u) << "the hostile value is echoed";

  writeText(d / "big.json", "[" + std::string(5000, ' ') + "]");
  const std::string e3 = errorOf([&] { io::loadJsonFile((d / "big.json").string(), 1000); });
  EXPECT_NE(e3.find("is larger than 1000 bytes"), std::string::npos) << e3;
  EXPECT_EQ(io::loadJsonFile((d / "big.json").string(), 10000), nlohmann::json::array());

  const std::string e4 = errorOf([] { io::loadJsonFile("/dev/zero"); });
  EXPECT_EQ(e4.rfind("/dev/zero: is a device", 0), 0u) << e4;
}
