#pragma once
// What an input path names, checked before any loader opens it (docs/reliability.md): inputs are
// regular files or dataset folders. A FIFO, device or socket is refused with a clear message
// (a loader may read an input twice, to detect its format and to load it, and a FIFO without a
// writer would block forever); a missing path, a symlink loop or a permission problem is an
// core::InputError naming the path, never a bare std::filesystem error.

#include <string>

namespace ocslam::io {

enum class InputKind { kRegularFile, kDirectory };

/// The kind of `path`; throws core::InputError(path, 0, ...) when it does not exist, cannot be
/// examined, or is neither a regular file nor a directory.
InputKind inputKind(const std::string& path);
/// Throws core::InputError(path, 0, ...) unless `path` is a regular file ("is a directory
/// (expected a file)" for a folder).
void requireRegularFile(const std::string& path);

}  // namespace ocslam::io
