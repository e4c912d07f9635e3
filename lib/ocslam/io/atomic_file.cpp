#include "ocslam/io/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <utility>

namespace ocslam::io {
namespace {

std::mutex g_mutex;
std::vector<std::string> g_inputs;

// Temporaries still on disk, in fixed slots so that a signal handler can unlink them without
// allocating or locking.
constexpr std::size_t kSlots = 256;
std::array<std::array<char, PATH_MAX>, kSlots> g_slot_path;
std::array<std::atomic<bool>, kSlots> g_slot_used{};

int addTemporary(const std::string& path) {
  for (std::size_t i = 0; i < kSlots; ++i) {
    bool expected = false;
    if (g_slot_used[i].load() || path.size() >= PATH_MAX) continue;
    std::memcpy(g_slot_path[i].data(), path.c_str(), path.size() + 1);
    if (g_slot_used[i].compare_exchange_strong(expected, true)) return static_cast<int>(i);
  }
  throw std::runtime_error(path + ": too many output files open at once");
}

void dropTemporary(const std::string& path) {
  for (std::size_t i = 0; i < kSlots; ++i)
    if (g_slot_used[i].load() && path == g_slot_path[i].data()) g_slot_used[i].store(false);
}

// Outputs already renamed onto their final names, in fixed slots so that the interrupt message
// can list them from a signal handler. The count goes on past the slots.
constexpr std::size_t kCommittedSlots = 64;
std::array<std::array<char, PATH_MAX>, kCommittedSlots> g_committed_path;
std::atomic<std::size_t> g_committed_count{0};

void recordCommitted(const std::string& path) {
  const std::size_t i = g_committed_count.load();
  if (i < kCommittedSlots) {
    const std::size_t n = std::min(path.size(), std::size_t{PATH_MAX - 1});
    std::memcpy(g_committed_path[i].data(), path.data(), n);
    g_committed_path[i][n] = '\0';
  }
  g_committed_count.store(i + 1);
}

// Blocks the interrupt signals while it exists, so that a batch's renames are not split.
class InterruptsHeld {
 public:
  InterruptsHeld() {
    sigset_t set;
    sigemptyset(&set);
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&set, sig);
    pthread_sigmask(SIG_BLOCK, &set, &old_);
  }
  ~InterruptsHeld() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
  InterruptsHeld(const InterruptsHeld&) = delete;
  InterruptsHeld& operator=(const InterruptsHeld&) = delete;

 private:
  sigset_t old_;
};

// The open batch, if any: (temporary, final) pairs waiting for their rename.
bool g_batch_open = false;
std::vector<std::pair<std::string, std::string>> g_batch;

std::string errnoText(int e) { return std::strerror(e); }

bool sameFile(const std::string& a, const std::string& b) {
  struct stat sa {
  }, sb{};
  if (::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

/// The file a write to `path` replaces: `path` itself, or the target of the symlink(s) it names.
std::string resolveTarget(const std::string& path) {
  struct stat ls {};
  if (::lstat(path.c_str(), &ls) != 0 || !S_ISLNK(ls.st_mode)) return path;
  char buf[PATH_MAX];
  if (::realpath(path.c_str(), buf) != nullptr) return buf;
  // A dangling link: write where it points.
  std::error_code ec;
  const std::filesystem::path link = std::filesystem::read_symlink(path, ec);
  if (ec) throw std::runtime_error(path + ": cannot resolve the symlink (" + ec.message() + ")");
  return link.is_absolute() ? link.string()
                            : (std::filesystem::path(path).parent_path() / link).string();
}

bool writeAll(int fd, const std::string& data) {
  const char* p = data.data();
  std::size_t left = data.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

void registerInputPath(const std::string& path) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_inputs.push_back(path);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    for (const auto& entry : std::filesystem::directory_iterator(path, ec))
      g_inputs.push_back(entry.path().string());
}

AtomicFile::AtomicFile(const std::string& path) : path_(path) {
  if (path.empty()) throw std::runtime_error("an output path is empty");
  target_ = resolveTarget(path);
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    for (const std::string& in : g_inputs)
      if (in == path || in == target_ || sameFile(in, path))
        throw std::runtime_error(path + ": refusing to overwrite an input file");
  }
  out_.precision(17);

  struct stat st {};
  if (::stat(target_.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    if (S_ISDIR(st.st_mode)) throw std::runtime_error(path + ": is a directory (expected a file)");
    if (S_ISSOCK(st.st_mode)) throw std::runtime_error(path + ": is a socket; refusing to write");
    // A device or a FIFO: written in place, never replaced. O_NONBLOCK makes opening a FIFO
    // without a reader fail (ENXIO) instead of blocking; writes are blocking again after.
    fd_ = ::open(target_.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0)
      throw std::runtime_error(
          path + ": cannot open for writing (" +
          (errno == ENXIO ? std::string("a FIFO nobody reads") : errnoText(errno)) + ")");
    ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) & ~O_NONBLOCK);
    return;
  }

  const std::filesystem::path dir = std::filesystem::path(target_).parent_path();
  static std::atomic<unsigned> counter{0};
  for (int attempt = 0; attempt < 10000 && fd_ < 0; ++attempt) {
    const std::string name =
        ".ocslam-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + ".tmp";
    tmp_ = (dir.empty() ? std::filesystem::path(name) : dir / name).string();
    fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd_ < 0 && errno != EEXIST)
      throw std::runtime_error(path + ": cannot create the output file (" + errnoText(errno) + ")");
  }
  if (fd_ < 0) throw std::runtime_error(path + ": cannot create a temporary output file");
  try {
    addTemporary(tmp_);
  } catch (...) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
    throw;
  }
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_ && !tmp_.empty()) {
    ::unlink(tmp_.c_str());
    dropTemporary(tmp_);
  }
}

void AtomicFile::commit() {
  if (committed_) return;
  const std::string data = out_.str();
  const bool written = writeAll(fd_, data);
  const int write_errno = errno;
  const int closed = ::close(fd_);
  fd_ = -1;
  if (!written) throw std::runtime_error(path_ + ": write error (" + errnoText(write_errno) + ")");
  if (closed != 0) throw std::runtime_error(path_ + ": write error (" + errnoText(errno) + ")");
  if (tmp_.empty()) {  // written in place
    committed_ = true;
    std::lock_guard<std::mutex> lock(g_mutex);
    recordCommitted(path_);
    return;
  }
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_batch_open) {
    g_batch.emplace_back(tmp_, target_);
    committed_ = true;  // the batch owns the temporary now
    return;
  }
  if (std::rename(tmp_.c_str(), target_.c_str()) != 0)
    throw std::runtime_error(path_ + ": cannot rename the temporary output into place (" +
                             errnoText(errno) + ")");
  dropTemporary(tmp_);
  recordCommitted(path_);
  committed_ = true;
}

OutputBatch::OutputBatch() {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_batch_open) throw std::logic_error("OutputBatch: a batch is already open");
  g_batch_open = true;
  g_batch.clear();
}

OutputBatch::~OutputBatch() {
  std::lock_guard<std::mutex> lock(g_mutex);
  for (const auto& [tmp, target] : g_batch) {
    ::unlink(tmp.c_str());
    dropTemporary(tmp);
  }
  g_batch.clear();
  g_batch_open = false;
}

std::vector<std::string> OutputBatch::commit() {
  std::lock_guard<std::mutex> lock(g_mutex);
  // An interrupt waits until every rename is done: the batch appears whole, never in part. (A
  // failing rename, e.g. a full directory, can still leave the earlier ones done; the error
  // names the output it failed on.)
  const InterruptsHeld held;
  std::vector<std::string> done;
  for (const auto& [tmp, target] : g_batch) {
    if (std::rename(tmp.c_str(), target.c_str()) != 0)
      throw std::runtime_error(target + ": cannot rename the temporary output into place (" +
                               errnoText(errno) + ")");
    dropTemporary(tmp);
    recordCommitted(target);
    done.push_back(target);
  }
  g_batch.clear();
  g_batch_open = false;
  return done;
}

void writeFileAtomically(const std::string& path, const std::string& content) {
  AtomicFile f(path);
  f.stream() << content;
  f.commit();
}

std::size_t committedOutputCount() { return g_committed_count.load(); }

void forgetCommittedOutputs() {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_committed_count.store(0);
}

std::size_t writeCommittedOutputs(int fd) {
  const std::size_t count = g_committed_count.load();
  for (std::size_t i = 0; i < count && i < kCommittedSlots; ++i) {
    const char* p = g_committed_path[i].data();
    [[maybe_unused]] ssize_t r = ::write(fd, "  ", 2);
    r = ::write(fd, p, std::strlen(p));
    r = ::write(fd, "\n", 1);
  }
  if (count > kCommittedSlots) {
    constexpr char more[] = "  ... and more\n";
    [[maybe_unused]] ssize_t r = ::write(fd, more, sizeof more - 1);
  }
  return count;
}

void removeOpenTemporaries() {
  // Called on the way out of a signal: no locking, no allocation.
  for (std::size_t i = 0; i < kSlots; ++i)
    if (g_slot_used[i].load()) ::unlink(g_slot_path[i].data());
}

}  // namespace ocslam::io
