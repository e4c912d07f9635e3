#pragma once
// Timed position fixes (GPS): text lines `t x y` (s, m, m), '#' comments, times increasing.
// vp_gps.txt of the Victoria Park raw data has this form.

#include <string>
#include <vector>

#include "ocslam/eval/reference.h"

namespace ocslam::io {

std::vector<eval::PositionFix> loadPositionFixes(const std::string& path);

}  // namespace ocslam::io
