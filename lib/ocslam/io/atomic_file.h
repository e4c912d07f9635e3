#pragma once
// AtomicFile: every output ocslam writes goes to "<path>.tmp.<pid>" first and is renamed onto
// `path` by commit(); a file that is never committed (error, exception, signal) is removed, so
// no half-written result is ever left under the final name. Refuses to write onto a path that
// is registered as an input.

#include <fstream>
#include <string>
#include <vector>

namespace ocslam::io {

class AtomicFile {
 public:
  explicit AtomicFile(const std::string& path);
  ~AtomicFile();  // removes the temporary file unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  /// Flushes, checks for write errors and renames onto the final path (throws on failure).
  void commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

/// Registers an input path; AtomicFile refuses to create an output that is the same file.
void registerInputPath(const std::string& path);
/// Writes `content` to `path` atomically.
void writeFileAtomically(const std::string& path, const std::string& content);
/// Removes every temporary file still open (called from signal handlers' exit path).
void removeOpenTemporaries();

}  // namespace ocslam::io
