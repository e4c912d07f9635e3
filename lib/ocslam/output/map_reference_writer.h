#pragma once
// The writer of the MAP reference file (docs/formats.md, "MAP reference"): what ocslam-map
// --out writes. The records and their reader are io/map_reference.h (replay reads the file
// for --reference, below this layer).

#include <string>

#include "ocslam/batch/map_problem.h"
#include "ocslam/io/map_reference.h"

namespace ocslam::output {

/// The reference a MAP result makes (covariances if it has them).
io::MapReference toMapReference(const batch::MapResult& result);

/// The file's text. `comment` (may be empty or several lines) is written as '#' lines after the
/// FORMAT line. Throws std::invalid_argument for what the format cannot hold (a non-finite
/// number, a negative landmark id, decreasing times).
std::string mapReferenceText(const io::MapReference& reference, const std::string& comment = "");

/// Writes the reference through io::AtomicFile (nothing is left under `path` on failure), with
/// the source and the solver summary as comments.
/// `extra_comment` (lines) is written after the summary.
void writeMapReference(const batch::MapResult& result, const std::string& path,
                       const std::string& extra_comment = "");
void writeMapReference(const io::MapReference& reference, const std::string& path,
                       const std::string& comment = "");

}  // namespace ocslam::output
