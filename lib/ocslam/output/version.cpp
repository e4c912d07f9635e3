#include "ocslam/output/version.h"

#ifndef OCSLAM_VERSION
#define OCSLAM_VERSION "unknown"
#endif

namespace ocslam::output {

const char* version() { return OCSLAM_VERSION; }

}  // namespace ocslam::output
