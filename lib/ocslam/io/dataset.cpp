#include "ocslam/io/dataset.h"

#include <filesystem>
#include <stdexcept>

#include "ocslam/io/corner_log.h"
#include "ocslam/io/input_file.h"
#include "ocslam/io/line_reader.h"

namespace ocslam::io {

const char* datasetFormatName(DatasetFormat f) {
  switch (f) {
    case DatasetFormat::kCornerLog:
      return "corner-log";
    case DatasetFormat::kVictoriaIsam:
      return "victoria-isam";
    case DatasetFormat::kVictoriaRaw:
      return "victoria-raw";
    case DatasetFormat::kMrclam:
      return "mrclam";
    case DatasetFormat::kG2o:
      return "g2o";
  }
  return "?";
}

DatasetFormat datasetFormatFromName(const std::string& name) {
  for (DatasetFormat f : {DatasetFormat::kCornerLog, DatasetFormat::kVictoriaIsam,
                          DatasetFormat::kVictoriaRaw, DatasetFormat::kMrclam, DatasetFormat::kG2o})
    if (name == datasetFormatName(f)) return f;
  throw std::invalid_argument(
      "unknown format '" + name +
      "' (expected corner-log, victoria-isam, victoria-raw, mrclam or g2o)");
}

DatasetFormat detectDatasetFormat(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (inputKind(path) == InputKind::kDirectory) {
    if (fs::exists(fs::path(path) / "Barcodes.dat", ec)) return DatasetFormat::kMrclam;
    if (fs::exists(fs::path(path) / "vp_laser_trees.txt", ec)) return DatasetFormat::kVictoriaRaw;
    throw UnknownFormatError(path, 0,
                             "cannot tell the format of this folder (expected Barcodes.dat for "
                             "MRCLAM or vp_laser_trees.txt for Victoria Park raw)");
  }
  LineReader reader(path);
  if (!reader.next())
    throw UnknownFormatError(path, reader.lineNumber() + 1,
                             "no records (expected 'FORMAT corner-log 1', ODOMETRY, LANDMARK or a "
                             "g2o VERTEX_/EDGE_ record as the first record)");
  const std::string first(reader.token(0));
  if (first == "FORMAT") return DatasetFormat::kCornerLog;
  if (first == "ODOMETRY" || first == "LANDMARK") return DatasetFormat::kVictoriaIsam;
  if (first.rfind("VERTEX_", 0) == 0 || first.rfind("EDGE_", 0) == 0 || first == "FIX")
    return DatasetFormat::kG2o;
  throw UnknownFormatError(path, reader.lineNumber(),
                           "cannot tell the format from the first record '" + first.substr(0, 40) +
                               "' (expected FORMAT corner-log 1, ODOMETRY, LANDMARK or a g2o "
                               "VERTEX_/EDGE_ record)");
}

Dataset loadDataset(const std::string& path, DatasetFormat format, const DatasetOptions& options) {
  Dataset d;
  d.format = format;
  switch (format) {
    case DatasetFormat::kCornerLog:
      d.recording = loadCornerLog(path);
      break;
    case DatasetFormat::kVictoriaIsam:
      d.recording = loadVictoriaParkGraph(path, options.victoria_graph);
      break;
    case DatasetFormat::kMrclam:
      d.recording = loadMrclam(path, options.mrclam);
      break;
    case DatasetFormat::kG2o:
      d.recording = loadG2o(path, options.g2o);
      break;
    case DatasetFormat::kVictoriaRaw: {
      const VictoriaRawData raw = loadVictoriaParkRaw(path, options.victoria_raw);
      d.recording = toRecording(raw, options.victoria_raw);
      for (const VictoriaGpsFix& g : raw.gps) d.gps.push_back({g.t, g.x, g.y});
      break;
    }
  }
  return d;
}

}  // namespace ocslam::io
