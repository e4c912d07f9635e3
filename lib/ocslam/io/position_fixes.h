#pragma once
// Timed position fixes (GPS): text lines `t x y` (s, m, m), '#' comments, times increasing.
// vp_gps.txt of the Victoria Park raw data has this form.

#include <string>
#include <vector>

#include "ocslam/core/position_fix.h"

namespace ocslam::io {

std::vector<core::PositionFix> loadPositionFixes(const std::string& path);

}  // namespace ocslam::io
