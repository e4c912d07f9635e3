// libFuzzer entry point of one loader; fuzz/CMakeLists.txt builds it once per loader with
// OCSLAM_FUZZ_TARGET set to the fuzz::Target enumerator (kCornerLog, kVictoriaIsam, ...).
// A finding is a crash, a sanitizer report, an exception other than core::InputError escaping, or
// a broken loader promise (fuzz/loader_fuzz.h), which aborts with its description.

#include <stdlib.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "loader_fuzz.h"

#ifndef OCSLAM_FUZZ_TARGET
#error "define OCSLAM_FUZZ_TARGET to a fuzz::Target enumerator, e.g. kCornerLog"
#endif

namespace {

std::string& workspaceDir() {
  static std::string dir;
  return dir;
}

void removeWorkspace() {
  std::error_code ec;
  if (!workspaceDir().empty()) std::filesystem::remove_all(workspaceDir(), ec);
}

/// One private folder per fuzzing process (libFuzzer -jobs / -fork run several), removed at exit.
ocslam::fuzz::Workspace& workspace() {
  static ocslam::fuzz::Workspace ws = [] {
    std::string tmpl = (std::filesystem::temp_directory_path() / "ocslam-fuzz-XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) {
      std::perror("mkdtemp");
      std::abort();
    }
    workspaceDir() = tmpl;
    std::atexit(removeWorkspace);
    return ocslam::fuzz::Workspace(tmpl);
  }();
  return ws;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string broken =
      ocslam::fuzz::runInput(ocslam::fuzz::Target::OCSLAM_FUZZ_TARGET, workspace(), data, size);
  if (!broken.empty()) {
    std::fprintf(stderr, "ocslam loader promise broken: %s\n", broken.c_str());
    std::abort();
  }
  return 0;
}
