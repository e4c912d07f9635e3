#include "ocslam/io/input_file.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>

#include "ocslam/core/input_error.h"

namespace ocslam::io {

InputKind inputKind(const std::string& path) {
  if (path.empty()) throw core::InputError("(empty path)", 0, "expected an input file or folder");
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int e = errno;
    if (e == ENOENT)
      throw core::InputError(path, 0, "cannot open the file for reading (no such file)");
    throw core::InputError(path, 0,
                           std::string("cannot examine the input (") + std::strerror(e) + ")");
  }
  if (S_ISREG(st.st_mode)) return InputKind::kRegularFile;
  if (S_ISDIR(st.st_mode)) return InputKind::kDirectory;
  const char* what = S_ISFIFO(st.st_mode)   ? "a FIFO or pipe"
                     : S_ISSOCK(st.st_mode) ? "a socket"
                                            : "a device";
  throw core::InputError(path, 0,
                         std::string("is ") + what +
                             "; inputs must be regular files or dataset folders (save the data "
                             "to a file first)");
}

void requireRegularFile(const std::string& path) {
  if (inputKind(path) == InputKind::kDirectory)
    throw core::InputError(path, 0, "is a directory (expected a file)");
}

}  // namespace ocslam::io
