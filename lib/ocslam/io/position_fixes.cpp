#include "ocslam/io/position_fixes.h"

#include "ocslam/io/line_reader.h"

namespace ocslam::io {

std::vector<core::PositionFix> loadPositionFixes(const std::string& path) {
  LineReader reader(path);
  std::vector<core::PositionFix> fixes;
  while (reader.next()) {
    reader.expectFields(3, "a position fix (t x y)");
    core::PositionFix f{reader.time(0, "t"), reader.coordinate(1, "x"), reader.coordinate(2, "y")};
    if (!fixes.empty() && f.t <= fixes.back().t)
      reader.fail("times must increase (previous fix at " + std::to_string(fixes.back().t) + ")");
    fixes.push_back(f);
  }
  if (fixes.empty()) throw core::InputError(path, 0, "no position fixes (expected lines t x y)");
  return fixes;
}

}  // namespace ocslam::io
