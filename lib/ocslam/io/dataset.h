#pragma once
// One entry point for every input ocslam reads: detects the format (where unambiguous) and
// dispatches to the one loader that knows it. Apps call this; nothing else guesses formats.

#include <string>
#include <vector>

#include "ocslam/core/input_error.h"
#include "ocslam/core/position_fix.h"
#include "ocslam/core/recording.h"
#include "ocslam/io/g2o.h"
#include "ocslam/io/mrclam.h"
#include "ocslam/io/victoria_park_isam.h"
#include "ocslam/io/victoria_park_raw.h"

namespace ocslam::io {

enum class DatasetFormat { kCornerLog, kVictoriaIsam, kVictoriaRaw, kMrclam, kG2o };

/// "corner-log", "victoria-isam", "victoria-raw", "mrclam", "g2o".
const char* datasetFormatName(DatasetFormat f);
/// Parses a format name; throws core::InputError-free std::invalid_argument on unknown names.
DatasetFormat datasetFormatFromName(const std::string& name);
/// What detectDatasetFormat throws when the content does not tell the format (a readable folder
/// or file of none it knows): the format has to be named (the apps' --format).
class UnknownFormatError : public core::InputError {
 public:
  using core::InputError::InputError;
};

/// Detects the format of `path`: a folder holding Barcodes.dat is MRCLAM, one holding
/// vp_laser_trees.txt is Victoria Park raw; a file whose first record is `FORMAT corner-log 1`
/// is a corner log, one starting with ODOMETRY or LANDMARK is the Victoria Park graph, one
/// starting with a VERTEX_... or EDGE_... record (or FIX) is a g2o file.
/// Throws UnknownFormatError when it cannot tell, core::InputError for a path it cannot read.
DatasetFormat detectDatasetFormat(const std::string& path);

struct DatasetOptions {
  VictoriaGraphOptions victoria_graph;
  VictoriaRawOptions victoria_raw;
  MrclamOptions mrclam;
  G2oOptions g2o;
};

struct Dataset {
  DatasetFormat format = DatasetFormat::kCornerLog;
  core::Recording recording;
  /// GPS fixes the dataset carries (Victoria Park raw), for Table IV-style scoring.
  std::vector<core::PositionFix> gps;
};

Dataset loadDataset(const std::string& path, DatasetFormat format, const DatasetOptions& options);

}  // namespace ocslam::io
