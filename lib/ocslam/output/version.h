#pragma once
// The version of ocslam (CMake's PROJECT_VERSION): what --version prints and what the result
// JSON's "version" field holds.

namespace ocslam::output {

/// "0.2.0" and the like; compiled in from the OCSLAM_VERSION definition (lib/CMakeLists.txt).
const char* version();

}  // namespace ocslam::output
