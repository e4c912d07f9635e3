#pragma once
// PositionFix: a timed position without heading (a GPS fix). Loaders produce them
// (io/position_fixes.h, Victoria Park raw) and eval/reference.h turns them into a reference.

namespace ocslam::core {

/// A GPS fix (or any timed position): time in s, position in m.
struct PositionFix {
  double t = 0, x = 0, y = 0;
};

}  // namespace ocslam::core
