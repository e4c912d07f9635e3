// ocslam-replay: replays a recording through the listed estimators and prints a table like the
// paper's Tables I, III and IV (estimators as columns, metrics as rows, total CPU time last),
// with JSON and per-step CSV beside it. Scores against the recording's TRUTH, a batch-MAP
// reference (--reference) or GPS (--gps).

#include <spdlog/spdlog.h>

#include <boost/program_options.hpp>
#include <filesystem>
#include <iostream>

#include "ocslam/app/app_main.h"
#include "ocslam/app/options.h"
#include "ocslam/app/plot.h"
#include "ocslam/batch/map_reference.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/eval/reference.h"
#include "ocslam/io/atomic_file.h"
#include "ocslam/io/dataset.h"
#include "ocslam/core/input_error.h"
#include "ocslam/io/position_fixes.h"
#include "ocslam/replay/evaluation.h"

namespace po = boost::program_options;
using namespace ocslam;

int main(int argc, char** argv) {
  return app::runMain("ocslam-replay", [&]() -> int {
    std::string input, format = "auto", filters, json_path, out_dir, reference_path, gps_path,
                       noise = "covariance", landmarks = "auto", tum_dir, plot_dir;
    double gps_max_dt = 0.1, gps_max_gap = 0.5;
    int max_poses = -1;
    io::DatasetOptions data_opt;
    estimators::EstimatorOptions est_opt;
    po::options_description desc(
        "ocslam-replay: replay a recording through SLAM estimators and score them\n\n"
        "Usage: ocslam-replay --input FILE|DIR [--format F] [--filters LIST] [--reference REF]\n"
        "                     [--gps FILE] [--json OUT] [--out-dir DIR] [--tum DIR] [--plot "
        "DIR]\n\n"
        "Options");
    desc.add_options()("help,h", "print this help")("input,i", po::value(&input),
                                                    "recording to replay (file or dataset folder)")(
        "format", po::value(&format)->default_value("auto"),
        "corner-log | victoria-isam | victoria-raw | mrclam | auto (detected)")(
        "filters,f", po::value(&filters)->default_value("all"),
        "estimators, comma separated: ideal-ekf std-ekf fej-ekf oc-ekf std-ukf oc-ukf full-ukf "
        "isam-like, "
        "or 'all' (every one the input supports except isam-like, which runs only when named: "
        "'all,isam-like'; ideal-ekf needs TRUTH lines)")(
        "reference,r", po::value(&reference_path),
        "score against this batch-MAP reference (ocslam-map --out) instead of TRUTH")(
        "gps", po::value(&gps_path),
        "score positions against GPS fixes (t x y per line); 'dataset' uses the dataset's own "
        "GPS (Victoria Park raw, the default there when no --reference is given)")(
        "gps-max-dt", po::value(&gps_max_dt)->default_value(0.1),
        "s: a step is scored only if a GPS fix is this close in time")(
        "gps-max-gap", po::value(&gps_max_gap)->default_value(0.5),
        "s: interpolate only between fixes at most this far apart (longer gaps are skipped)")(
        "landmarks", po::value(&landmarks)->default_value("auto"),
        "landmarks scored against a MAP reference: known (the KNOWN corners only, as the "
        "paper's Table III), all, or auto (known when the recording has KNOWN lines)")(
        "noise", po::value(&noise)->default_value("covariance"),
        "Victoria Park graph noise numbers: covariance (victoria_park.txt) or sqrt-information "
        "(iSAM's copy)")("robot", po::value(&data_opt.mrclam.robot)->default_value(1),
                         "MRCLAM robot (1-5)")("max-poses", po::value(&max_poses),
                                               "keep only the first N poses / scans")(
        "json,j", po::value(&json_path), "write the results as JSON to this file")(
        "out-dir,o", po::value(&out_dir),
        "write per-step robot estimates and covariances, one CSV per estimator, and the final "
        "maps (<estimator>_landmarks.csv, reference_landmarks.csv) to this folder")(
        "tum", po::value(&tum_dir),
        "write the trajectories as TUM (<estimator>.tum: t x y 0 0 0 qz qw) and 2-D "
        "(<estimator>.pose2d: t x y phi + 3x3 covariance) files, and the reference's, to DIR")(
        "plot", po::value(&plot_dir),
        "draw trajectory, error and NEES figures into DIR (tools/plot_ocslam.py; needs "
        "python3-matplotlib, else a note; writes the --out-dir files there unless given)")(
        "gate", po::bool_switch(&est_opt.gate), "reject outliers by a chi-square Mahalanobis gate")(
        "gate-probability", po::value(&est_opt.gate_probability)->default_value(0.997),
        "probability of the gate's chi-square quantile")(
        "health-interval",
        po::value(&est_opt.health_interval)->default_value(est_opt.health_interval),
        "full PSD test of the covariance every N steps (cheap checks every step; 0: cheap only)")(
        "quiet,q", "print only the table");
    po::variables_map vm;
    if (!app::parseOptions(argc, argv, desc, &vm)) return app::kExitOk;
    if (input.empty()) throw app::UsageError("--input is required");
    if (est_opt.health_interval < 0) throw app::UsageError("--health-interval must be >= 0");
    if (vm.count("quiet")) spdlog::set_level(spdlog::level::warn);
    io::registerInputPath(input);
    if (!reference_path.empty()) io::registerInputPath(reference_path);
    if (!gps_path.empty() && gps_path != "dataset") io::registerInputPath(gps_path);

    const auto noise_format = io::noiseFormatFromName(noise);
    if (!noise_format) throw app::UsageError("--noise must be covariance or sqrt-information");
    data_opt.victoria_graph.noise = *noise_format;
    if (max_poses > 0) {
      data_opt.victoria_graph.max_poses = max_poses;
      data_opt.victoria_raw.max_scans = max_poses;
      data_opt.mrclam.max_poses = max_poses;
    }
    const io::DatasetFormat fmt =
        format == "auto" ? io::detectDatasetFormat(input) : io::datasetFormatFromName(format);
    io::Dataset data = io::loadDataset(input, fmt, data_opt);
    core::Recording& rec = data.recording;
    if (max_poses > 0 && fmt == io::DatasetFormat::kCornerLog &&
        rec.steps.size() > static_cast<std::size_t>(max_poses)) {
      rec.steps.resize(max_poses);
      if (!rec.truth.empty()) rec.truth.resize(max_poses);
    }

    // The reference, in order of precedence: --reference, --gps, TRUTH.
    eval::Reference reference;
    bool scored = false;
    if (!reference_path.empty()) {
      const batch::MapReference ref = batch::loadMapReference(reference_path);
      if (ref.poses.size() < rec.steps.size())
        throw core::InputError(reference_path, 0,
                             "expected " + std::to_string(rec.steps.size()) +
                                 " POSE records (one per step of the input), found " +
                                 std::to_string(ref.poses.size()));
      std::vector<int> ids;
      const bool known_only = landmarks == "known" || (landmarks == "auto" && !rec.known.empty());
      if (landmarks != "known" && landmarks != "all" && landmarks != "auto")
        throw app::UsageError("--landmarks must be known, all or auto");
      if (known_only)
        for (const auto& [id, k] : rec.known) ids.push_back(id);
      if (known_only && ids.empty()) throw app::UsageError("--landmarks known: no KNOWN lines");
      std::vector<core::Pose2> poses;
      for (const batch::ReferencePose& p : ref.poses) poses.push_back(p.x);
      if (poses.size() > rec.steps.size()) poses.resize(rec.steps.size());  // --max-poses
      std::map<int, Eigen::Vector2d> lms;
      for (const auto& [id, l] : ref.landmarks) lms[id] = l.p;
      reference = eval::trajectoryReference(rec, poses, lms, ids);
      scored = true;
    } else if (!gps_path.empty() || (fmt == io::DatasetFormat::kVictoriaRaw && !data.gps.empty())) {
      const auto fixes =
          gps_path.empty() || gps_path == "dataset" ? data.gps : io::loadPositionFixes(gps_path);
      if (fixes.empty()) throw app::UsageError("--gps dataset: this dataset has no GPS");
      reference = eval::gpsReference(rec, fixes, gps_max_dt, gps_max_gap);
      scored = true;
    } else if (rec.hasTruth()) {
      reference = eval::truthReference(rec);
      scored = true;
    }

    const auto names = registry::parseEstimatorList(filters, rec.hasTruth());
    if (!plot_dir.empty()) {
      std::filesystem::create_directories(plot_dir);
      if (out_dir.empty()) out_dir = plot_dir;
    }
    if (!out_dir.empty()) std::filesystem::create_directories(out_dir);
    if (!tum_dir.empty()) std::filesystem::create_directories(tum_dir);
    spdlog::info("{} ({}): {} poses, {} landmarks, {} measurements; reference: {}", input,
                 io::datasetFormatName(fmt), rec.steps.size(), rec.landmarkCount(),
                 rec.measurementCount(), scored ? reference.kind : "none");
    if (scored)
      spdlog::info("{} of {} poses have a reference pose", reference.validCount(),
                   rec.steps.size());

    std::vector<eval::EstimatorReport> reports;
    std::vector<replay::EstimatorRun> runs;
    for (const std::string& name : names) {
      spdlog::info("running {} ...", name);
      runs.push_back(replay::runAndScore(rec, name, est_opt, scored ? &reference : nullptr));
      reports.push_back(runs.back().report);
    }
    std::string title = "Replay of " + input;
    if (scored) title += " (scored against " + reference.kind + ")";
    std::cout << eval::formatTable(title, reports);

    if (!json_path.empty()) {
      nlohmann::json j;
      j["input"] = input;
      j["format"] = io::datasetFormatName(fmt);
      j["reference"] = scored ? nlohmann::json(reference.kind) : nlohmann::json(nullptr);
      j["poses"] = rec.steps.size();
      j["landmarks"] = rec.landmarkCount();
      j["measurements"] = rec.measurementCount();
      j["filters"] = nlohmann::json::array();
      for (const auto& r : reports) j["filters"].push_back(eval::toJson(r));
      io::writeFileAtomically(json_path, j.dump(2) + "\n");
    }
    if (!out_dir.empty()) {
      for (const auto& run : runs) {
        replay::writeTrajectoryCsv(out_dir + "/" + run.report.name + ".csv", run,
                                   scored ? &reference : nullptr);
        replay::writeLandmarksCsv(out_dir + "/" + run.report.name + "_landmarks.csv", run);
      }
      if (scored && !reference.landmarks.empty())
        replay::writeReferenceLandmarksCsv(out_dir + "/reference_landmarks.csv", reference);
    }
    if (!tum_dir.empty()) {
      for (const auto& run : runs) replay::writeTrajectoryTum(tum_dir, run);
      if (scored && !replay::writeReferenceTum(tum_dir, rec, reference))
        spdlog::info("--tum: the {} reference has no headings, so no reference.tum",
                     reference.kind);
    }
    if (!plot_dir.empty()) {
      std::string plot_title = "Replay of " + std::filesystem::path(input).filename().string();
      if (scored) plot_title += " vs " + reference.kind;
      std::vector<std::string> args = {"replay",   "--csv",       out_dir,
                                       "--out",    plot_dir,      "--title",
                                       plot_title, "--reference", scored ? reference.kind : "none"};
      if (fmt == io::DatasetFormat::kVictoriaIsam)  // its t is the step index (docs/datasets.md)
        args.insert(args.end(), {"--time-label", "pose index (the graph has no times)"});
      for (const auto& run : runs) args.push_back(run.report.name);
      return app::runPlotScript(app::toolsDir(), args);
    }
    return app::kExitOk;
  });
}
