#include "ocslam/io/atomic_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <mutex>
#include <stdexcept>

namespace ocslam::io {
namespace {

std::mutex g_mutex;
std::vector<std::string> g_inputs;
std::vector<std::string> g_open_temporaries;

bool sameFile(const std::string& a, const std::string& b) {
  struct stat sa {
  }, sb{};
  if (::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

}  // namespace

void registerInputPath(const std::string& path) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_inputs.push_back(path);
}

AtomicFile::AtomicFile(const std::string& path)
    : path_(path), tmp_(path + ".tmp." + std::to_string(::getpid())) {
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    for (const std::string& in : g_inputs)
      if (in == path || sameFile(in, path))
        throw std::runtime_error(path + ": refusing to overwrite an input file");
    g_open_temporaries.push_back(tmp_);
  }
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) {
    std::lock_guard<std::mutex> lock(g_mutex);
    g_open_temporaries.erase(
        std::remove(g_open_temporaries.begin(), g_open_temporaries.end(), tmp_),
        g_open_temporaries.end());
    throw std::runtime_error(path + ": cannot create the output file");
  }
  out_.precision(17);
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::remove(tmp_.c_str());
  }
  std::lock_guard<std::mutex> lock(g_mutex);
  g_open_temporaries.erase(std::remove(g_open_temporaries.begin(), g_open_temporaries.end(), tmp_),
                           g_open_temporaries.end());
}

void AtomicFile::commit() {
  out_.flush();
  if (!out_) throw std::runtime_error(path_ + ": write error");
  out_.close();
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0)
    throw std::runtime_error(path_ + ": cannot rename the temporary output into place");
  committed_ = true;
}

void writeFileAtomically(const std::string& path, const std::string& content) {
  AtomicFile f(path);
  f.stream() << content;
  f.commit();
}

void removeOpenTemporaries() {
  // Called on the way out of a signal: no locking (the lock may be held by the interrupted code).
  for (const std::string& t : g_open_temporaries) ::unlink(t.c_str());
}

}  // namespace ocslam::io
