#include "ocslam/app/input.h"

#include <stdexcept>

#include "ocslam/batch/map_problem.h"
#include "ocslam/io/atomic_file.h"

namespace ocslam::app {

io::DatasetFormat inputFormat(const InputOptions& input) {
  return input.format == "auto" ? io::detectDatasetFormat(input.path)
                                : io::datasetFormatFromName(input.format);
}

io::Dataset loadInput(const InputOptions& input, io::DatasetFormat format) {
  io::registerInputPath(input.path);
  const auto noise = io::noiseFormatFromName(input.noise);
  if (!noise) throw std::invalid_argument("--noise must be covariance or sqrt-information");
  io::DatasetOptions opt;
  opt.victoria_graph.noise = *noise;
  opt.mrclam.robot = input.robot;
  if (input.max_poses > 0) {
    opt.victoria_graph.max_poses = input.max_poses;
    opt.victoria_raw.max_scans = input.max_poses;
    opt.mrclam.max_poses = input.max_poses;
  }
  io::Dataset data = io::loadDataset(input.path, format, opt);
  if (input.max_poses > 0 && format != io::DatasetFormat::kVictoriaRaw)
    data.recording = batch::firstSteps(data.recording, input.max_poses);
  return data;
}

}  // namespace ocslam::app
