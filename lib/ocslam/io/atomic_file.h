#pragma once
// AtomicFile: how every output ocslam writes reaches the disk (docs/reliability.md).
//
//   - A regular (or not yet existing) output is written to a temporary file created with
//     O_CREAT | O_EXCL | O_NOFOLLOW in the output's own folder, under a short name of its own
//     (".ocslam-<pid>-<n>.tmp", so an output name of the file system's maximum length still
//     works and a planted symlink is never followed), and renamed onto the final name by
//     commit(). A file that is never committed (error, exception, signal) is removed, so no
//     half-written result is ever left under the final name.
//   - An output path that is a symlink is resolved first: the link is kept and its target is
//     replaced.
//   - An existing output that is not a regular file is never replaced: a character or block
//     device (/dev/null, /dev/full) or a FIFO with a reader is written in place; a FIFO without
//     a reader, a socket or a directory is refused.
//   - An output that is the same file as a registered input (by path or by device and inode) is
//     refused. Registering a folder registers every file in it.
//   - Inside an OutputBatch, commit() only finishes the temporary; the renames happen together in
//     OutputBatch::commit(), so a command's outputs appear all at once or not at all.
//
// Errors are std::runtime_error with the output path first ("PATH: what went wrong").

#include <sstream>
#include <string>
#include <vector>

namespace ocslam::io {

class AtomicFile {
 public:
  explicit AtomicFile(const std::string& path);
  ~AtomicFile();  // removes the temporary file unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// The content, buffered in memory until commit() (numbers at 17 significant digits).
  std::ostream& stream() { return out_; }
  /// Writes the content, checks for write errors and renames onto the final path (deferred to
  /// OutputBatch::commit() inside a batch). Throws std::runtime_error on failure.
  void commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_;    ///< as given
  std::string target_;  ///< the file actually replaced (symlinks resolved)
  std::string tmp_;     ///< temporary name (empty when written in place)
  int fd_ = -1;
  std::ostringstream out_;
  bool committed_ = false;
};

/// Groups the outputs of one command: while it exists, AtomicFile::commit() leaves each output
/// under its temporary name; commit() renames them all, the destructor removes them unless
/// committed. One batch at a time (nested batches are refused).
class OutputBatch {
 public:
  OutputBatch();
  ~OutputBatch();
  OutputBatch(const OutputBatch&) = delete;
  OutputBatch& operator=(const OutputBatch&) = delete;
  /// Renames every finished output onto its final name; returns the final paths.
  std::vector<std::string> commit();
};

/// Registers an input path; AtomicFile refuses to create an output that is the same file. A
/// folder registers itself and every file in it.
void registerInputPath(const std::string& path);
/// Writes `content` to `path` atomically.
void writeFileAtomically(const std::string& path, const std::string& content);
/// Writes one line "  PATH" per output renamed onto its final name so far in this process (the
/// first 64) and returns their count. Async-signal-safe: the interrupt message lists what was
/// complete before the signal.
std::size_t writeCommittedOutputs(int fd);
/// How many outputs have been renamed onto their final names so far (async-signal-safe).
std::size_t committedOutputCount();
/// Forgets the outputs committed so far, for a process that runs several commands in turn (the
/// tests); an app runs one command and never needs it.
void forgetCommittedOutputs();
/// Removes every temporary file still open (called from signal handlers' exit path).
void removeOpenTemporaries();

}  // namespace ocslam::io
