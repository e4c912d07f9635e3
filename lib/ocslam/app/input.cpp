#include "ocslam/app/input.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "ocslam/app/app_main.h"
#include "ocslam/app/cli.h"
#include "ocslam/app/flag_errors.h"
#include "ocslam/batch/map_problem.h"
#include "ocslam/io/atomic_file.h"
#include "ocslam/io/mrclam.h"
#include "ocslam/output/json_keys.h"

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

std::string robotList(const std::vector<int>& robots) {
  std::string out;
  for (int r : robots) out += (out.empty() ? "" : ",") + std::to_string(r);
  return out;
}

/// True if a robot of `dir` other than `robot` has a ground-truth file (what
/// io::fitMrclamNoise fits on).
bool otherRobotHasVicon(const std::string& dir, int robot) {
  for (int r = 1; r <= 5; ++r)
    if (r != robot &&
        std::filesystem::exists(dir + "/Robot" + std::to_string(r) + "_Groundtruth.dat"))
      return true;
  return false;
}

/// Applies --mrclam-noise to `opt` (whose v_scale, w_scale are already set) and records it.
void applyMrclamNoise(const InputOptions& input, io::MrclamOptions* opt, MrclamSettings* out) {
  if (input.mrclam_noise != "auto" && input.mrclam_noise != "fixed")
    throw UsageError("--mrclam-noise: expected auto or fixed, found '" +
                     input.mrclam_noise.substr(0, 40) + "'");
  io::MrclamNoise& noise = out->noise;
  if (input.mrclam_noise == "auto" && otherRobotHasVicon(input.path, input.robot)) {
    io::OdometryScale scale;
    scale.v_scale = opt->v_scale;
    scale.w_scale = opt->w_scale;
    try {
      noise = io::fitMrclamNoise(input.path, input.robot, scale);
    } catch (const core::InputError& e) {
      throw withHint(e, " (--mrclam-noise auto)");
    }
    out->noise_source = "leave-one-out";
    opt->velocity_noise_density = noise.velocity_noise_density;
    opt->turn_rate_noise_density = noise.turn_rate_noise_density;
    opt->sigma_range = noise.sigma_range;
    opt->sigma_bearing = noise.sigma_bearing;
    spdlog::info(
        "MRCLAM noise (auto, fitted on robots {}: {} windows of {} s, {} dropped for Vicon gaps, "
        "{} / {} rejected as outliers of v / w; {} sightings, {} / {} rejected in range / "
        "bearing): q_v {:.3e} m^2/s, q_w {:.3e} rad^2/s, sigma_range {:.4f} m, sigma_bearing "
        "{:.4f} rad (none rejected: {:.3e}, {:.3e}, {:.4f}, {:.4f})",
        robotList(noise.robots), noise.windows, noise.window_s, noise.windows_vicon_gap,
        noise.velocity_windows_rejected, noise.turn_rate_windows_rejected, noise.measurements,
        noise.range_rejected, noise.bearing_rejected, noise.velocity_noise_density,
        noise.turn_rate_noise_density, noise.sigma_range, noise.sigma_bearing,
        noise.velocity_noise_density_untrimmed, noise.turn_rate_noise_density_untrimmed,
        noise.sigma_range_untrimmed, noise.sigma_bearing_untrimmed);
    return;
  }
  noise.velocity_noise_density = opt->velocity_noise_density;
  noise.turn_rate_noise_density = opt->turn_rate_noise_density;
  noise.sigma_range = opt->sigma_range;
  noise.sigma_bearing = opt->sigma_bearing;
  out->noise_source = "fixed";
  spdlog::info(
      "MRCLAM noise (fixed{}): q_v {:.3e} m^2/s, q_w {:.3e} rad^2/s, sigma_range {:.4f} m, "
      "sigma_bearing {:.4f} rad: SOURCE.md's figures from mrclam7's Vicon (every robot's, its "
      "own included; not this folder's own truth unless it is mrclam7; docs/datasets.md)",
      input.mrclam_noise == "auto" ? ", as no other robot of this folder has Vicon" : "",
      noise.velocity_noise_density, noise.turn_rate_noise_density, noise.sigma_range,
      noise.sigma_bearing);
}

}  // namespace

void addMrclamSettingsJson(const MrclamSettings& s, nlohmann::json* root) {
  if (!s.applied) return;
  (*root)[output::keys::kRobot] = s.robot;  // with "input", what ocslam-table --compare pairs by
  nlohmann::json scale = {{"robot", s.robot},
                          {"v_scale", s.v_scale},
                          {"w_scale", s.w_scale},
                          {"source", s.odometry_scale_source},
                          {"robots", s.odometry_scale_fit.robots},
                          {"windows", s.odometry_scale_fit.windows}};
  (*root)["mrclam_odometry_scale"] = scale;
  const io::MrclamNoise& n = s.noise;
  (*root)["mrclam_noise"] = {{"robot", s.robot},
                             {"q_v", n.velocity_noise_density},
                             {"q_w", n.turn_rate_noise_density},
                             {"sigma_range", n.sigma_range},
                             {"sigma_bearing", n.sigma_bearing},
                             {"source", s.noise_source},
                             {"robots", n.robots},
                             {"window_s", n.window_s},
                             {"windows", n.windows},
                             {"windows_vicon_gap", n.windows_vicon_gap},
                             {"velocity_windows_rejected", n.velocity_windows_rejected},
                             {"turn_rate_windows_rejected", n.turn_rate_windows_rejected},
                             {"measurements", n.measurements},
                             {"measurements_vicon_gap", n.measurements_vicon_gap},
                             {"range_rejected", n.range_rejected},
                             {"bearing_rejected", n.bearing_rejected},
                             {"untrimmed",
                              {{"q_v", n.velocity_noise_density_untrimmed},
                               {"q_w", n.turn_rate_noise_density_untrimmed},
                               {"sigma_range", n.sigma_range_untrimmed},
                               {"sigma_bearing", n.sigma_bearing_untrimmed}}}};
}

void addMrclamOptions(Cli& cli, InputOptions* input) {
  namespace po = boost::program_options;
  cli.add()("robot", po::value(&input->robot)->default_value(input->robot), "MRCLAM robot (1-5)")(
      "known-landmarks", po::value(&input->known_landmarks)->value_name("LIST"),
      "MRCLAM: landmark subjects (e.g. 6,9,11,16,19) whose surveyed positions become KNOWN "
      "landmarks (MAP priors; the `known` scoring set)")(
      "odometry-scale", po::value(&input->odometry_scale)->default_value(input->odometry_scale),
      "MRCLAM: scale the commanded odometry: V,W, or auto (fitted on the other robots' Vicon; "
      "docs/datasets.md)")(
      "mrclam-noise", po::value(&input->mrclam_noise)->default_value(input->mrclam_noise),
      "MRCLAM: the odometry and measurement noise: fixed (mrclam7's figures, SOURCE.md) or auto "
      "(fitted on the other robots' Vicon, fixed without it; docs/datasets.md)");
  cli.range("robot", Cli::between(1, 5));
}

io::DatasetFormat inputFormat(const InputOptions& input) {
  if (input.format != "auto") return io::datasetFormatFromName(input.format);
  try {
    return io::detectDatasetFormat(input.path);
  } catch (const io::UnknownFormatError& e) {
    throw withHint(e, "; give --format");
  }
}

io::Dataset loadInput(const InputOptions& input, io::DatasetFormat format,
                      MrclamSettings* mrclam_out) {
  io::registerInputPath(input.path);
  const auto noise = io::noiseFormatFromName(input.noise);
  if (!noise) throw std::invalid_argument("--noise must be covariance or sqrt-information");
  io::DatasetOptions opt;
  opt.victoria_graph.noise = *noise;
  opt.mrclam.robot = input.robot;
  const bool mrclam = format == io::DatasetFormat::kMrclam;
  if (!mrclam && (!input.known_landmarks.empty() || input.odometry_scale != "1,1" ||
                  input.mrclam_noise != "fixed"))
    throw UsageError(
        "--known-landmarks, --odometry-scale and --mrclam-noise apply to MRCLAM inputs only");
  MrclamSettings settings;
  if (mrclam) {
    settings.applied = true;
    settings.robot = input.robot;
    opt.mrclam.known_subjects = parseSubjects(input.known_landmarks);
    if (input.odometry_scale == "auto") {
      io::OdometryScale fit;
      try {
        fit = io::fitOdometryScale(input.path, input.robot);
      } catch (const core::InputError& e) {
        throw withHint(e, " (--odometry-scale auto)");
      }
      opt.mrclam.v_scale = fit.v_scale;
      opt.mrclam.w_scale = fit.w_scale;
      settings.odometry_scale_source = "leave-one-out";
      settings.odometry_scale_fit = fit;
      spdlog::info(
          "odometry scale (auto, fitted on robots {} over {} windows of 1 s): v {:.4f}, "
          "w {:.4f}",
          robotList(fit.robots), fit.windows, fit.v_scale, fit.w_scale);
    } else {
      const auto [v, w] = parseScales(input.odometry_scale);
      opt.mrclam.v_scale = v;
      opt.mrclam.w_scale = w;
    }
    settings.v_scale = opt.mrclam.v_scale;
    settings.w_scale = opt.mrclam.w_scale;
    applyMrclamNoise(input, &opt.mrclam, &settings);
  }
  if (mrclam_out) *mrclam_out = settings;
  if (input.max_poses > 0) {
    opt.victoria_graph.max_poses = input.max_poses;
    opt.victoria_raw.max_scans = input.max_poses;
    opt.mrclam.max_poses = input.max_poses;
  }
  io::Dataset data;
  try {
    data = io::loadDataset(input.path, format, opt);
  } catch (const io::KnownSubjectsError& e) {
    throw withHint(e, "; see --known-landmarks");
  }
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
