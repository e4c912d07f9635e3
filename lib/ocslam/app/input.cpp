#include "ocslam/app/input.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "ocslam/app/app_main.h"
#include "ocslam/app/cli.h"
#include "ocslam/batch/map_problem.h"
#include "ocslam/io/atomic_file.h"
#include "ocslam/io/mrclam.h"

namespace ocslam::app {
namespace {

std::vector<int> parseSubjects(const std::string& list) {
  std::vector<int> out;
  if (list.empty()) return out;
  std::stringstream ss(list);
  for (std::string item; std::getline(ss, item, ',');) {
    char* end = nullptr;
    const long v = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || v < 6 || v > 100000)
      throw UsageError(
          "--known-landmarks: expected landmark subject ids (6 or more) separated "
          "by commas, found '" +
          item.substr(0, 20) + "'");
    if (std::find(out.begin(), out.end(), static_cast<int>(v)) == out.end())
      out.push_back(static_cast<int>(v));
  }
  if (!list.empty() && list.back() == ',')
    throw UsageError("--known-landmarks: an empty item in '" + list.substr(0, 40) + "'");
  return out;
}

std::pair<double, double> parseScales(const std::string& text) {
  const std::size_t comma = text.find(',');
  const auto number = [&](const std::string& s) {
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || !std::isfinite(v) || v < 0.1 || v > 10.0)
      throw UsageError(
          "--odometry-scale: expected auto or V,W with scales from 0.1 to 10, found '" +
          text.substr(0, 40) + "'");
    return v;
  };
  if (comma == std::string::npos) number("");
  return {number(text.substr(0, comma)), number(text.substr(comma + 1))};
}

}  // namespace

void addMrclamOptions(Cli& cli, InputOptions* input) {
  namespace po = boost::program_options;
  cli.add()("robot", po::value(&input->robot)->default_value(input->robot), "MRCLAM robot (1-5)")(
      "known-landmarks", po::value(&input->known_landmarks)->value_name("LIST"),
      "MRCLAM: landmark subjects (e.g. 6,9,11,16,19) whose surveyed positions become KNOWN "
      "landmarks (MAP priors; the `known` scoring set)")(
      "odometry-scale", po::value(&input->odometry_scale)->default_value(input->odometry_scale),
      "MRCLAM: scale the commanded odometry: V,W, or auto (fitted on the other robots' Vicon; "
      "docs/datasets.md)");
  cli.range("robot", Cli::between(1, 5));
}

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
  const bool mrclam = format == io::DatasetFormat::kMrclam;
  if (!mrclam && (!input.known_landmarks.empty() || input.odometry_scale != "1,1"))
    throw UsageError("--known-landmarks and --odometry-scale apply to MRCLAM inputs only");
  if (mrclam) {
    opt.mrclam.known_subjects = parseSubjects(input.known_landmarks);
    if (input.odometry_scale == "auto") {
      const io::OdometryScale fit = io::fitOdometryScale(input.path, input.robot);
      opt.mrclam.v_scale = fit.v_scale;
      opt.mrclam.w_scale = fit.w_scale;
      std::string robots;
      for (int r : fit.robots) robots += (robots.empty() ? "" : ",") + std::to_string(r);
      spdlog::info(
          "odometry scale (auto, fitted on robots {} over {} windows of 1 s): v {:.4f}, "
          "w {:.4f}",
          robots, fit.windows, fit.v_scale, fit.w_scale);
    } else {
      const auto [v, w] = parseScales(input.odometry_scale);
      opt.mrclam.v_scale = v;
      opt.mrclam.w_scale = w;
    }
  }
  if (input.max_poses > 0) {
    opt.victoria_graph.max_poses = input.max_poses;
    opt.victoria_raw.max_scans = input.max_poses;
    opt.mrclam.max_poses = input.max_poses;
  }
  io::Dataset data = io::loadDataset(input.path, format, opt);
  if (mrclam && !data.recording.hasTruth() && !data.recording.known.empty())
    spdlog::info(
        "no Vicon: START ({:.3f}, {:.3f}, {:.4f}) resected from the KNOWN landmarks' first "
        "sightings, sigma {} m, {} rad (docs/datasets.md)",
        data.recording.start(0), data.recording.start(1), data.recording.start(2),
        opt.mrclam.resected_sigma_xy, opt.mrclam.resected_sigma_phi);
  if (input.max_poses > 0 && format != io::DatasetFormat::kVictoriaRaw)
    data.recording = batch::firstSteps(data.recording, input.max_poses);
  return data;
}

}  // namespace ocslam::app
