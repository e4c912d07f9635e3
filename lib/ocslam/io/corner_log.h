#pragma once
// Loader and writer of the indoor corner-feature log, version 1
// (docs/formats.md, "Corner log (corner-log 1)").
//
// The loader is the one place that knows the format. It builds a Recording with the unicycle
// motion model and the range-bearing measurement model:
//   steps[k]   per ODOM line: t, control o = (v, w), Q = diag(sv^2, sw^2);
//              its observations are the CORNER lines of that pose, in file order,
//              z = (range, wrap(bearing)), R = diag(sr^2, sb^2), Observation::line = source line;
//   start      from START, start_cov = diag(sx^2, sy^2, sphi^2);
//   truth[k]   from the TRUTH line that follows the k-th ODOM (all ODOM lines have one, or none);
//   truth_landmarks from TRUTH_CORNER, known from KNOWN.
// Every malformed line is an core::InputError "file:line: what was expected".

#include <string>

#include "ocslam/core/recording.h"

namespace ocslam::io {

/// The only format line this loader accepts.
inline constexpr const char* kCornerLogFormatLine = "FORMAT corner-log 1";

/// Reads a corner-log file; throws core::InputError on anything docs/formats.md rejects.
core::Recording loadCornerLog(const std::string& path);

/// Writes `recording` as a corner log through io::AtomicFile. Every number is written in the
/// shortest decimal form that reads back to the same double (at most 17 significant digits), so
/// loadCornerLog returns bit-identical numbers. Throws std::invalid_argument if the recording
/// cannot be expressed in the format (not unicycle / range-bearing, non-diagonal covariances,
/// missing landmark ids), std::runtime_error on write errors.
void writeCornerLog(const core::Recording& recording, const std::string& path);

/// The text writeCornerLog writes (same checks), for callers that want it in memory.
std::string cornerLogText(const core::Recording& recording);

}  // namespace ocslam::io
