#include "ocslam/app/replay_command.h"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <iostream>

#include "ocslam/app/app_main.h"
#include "ocslam/app/flag_errors.h"
#include "ocslam/app/plot.h"
#include "ocslam/io/atomic_file.h"
#include "ocslam/output/replay_files.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/replay/evaluation.h"

namespace ocslam::app {
namespace {

/// replay::selectReference, with the flag in front of what it refuses: the dataset's own GPS
/// when it has none (--gps dataset, unless --reference takes precedence), else the scoring set
/// (--landmarks). Those are the only values it refuses with std::invalid_argument.
std::optional<eval::Reference> referenceOf(const io::Dataset& data,
                                           const replay::ReferenceRequest& request) {
  const bool own_gps = request.map_path.empty() && request.gps_path == "dataset";
  return namingFlag(own_gps ? "--gps dataset" : "--landmarks",
                    [&] { return replay::selectReference(data, request); });
}

}  // namespace

int runReplay(ReplayCommand c) {
  if (c.estimator.health_interval < 0) throw UsageError("--health-interval must be >= 0");
  if (!c.reference.map_path.empty()) io::registerInputPath(c.reference.map_path);
  c.reference.input_truncated = c.input.max_poses > 0;
  if (!c.reference.gps_path.empty() && c.reference.gps_path != "dataset")
    io::registerInputPath(c.reference.gps_path);
  const io::DatasetFormat fmt = inputFormat(c.input);
  MrclamSettings mrclam;
  const io::Dataset data = loadInput(c.input, fmt, &mrclam);
  const core::Recording& rec = data.recording;
  const std::optional<eval::Reference> reference = referenceOf(data, c.reference);
  const eval::Reference* ref = reference ? &*reference : nullptr;

  const auto names = registry::parseEstimatorList(c.filters, rec.hasTruth());
  const eval::AlignmentMode align =
      namingFlag("--align", [&] { return eval::parseAlignmentMode(c.align); });
  if (align == eval::AlignmentMode::kFirstPose && ref && !ref->has_heading)
    throw UsageError("--align first-pose needs a reference with headings (not GPS)");
  if (!c.plot_dir.empty()) {
    std::filesystem::create_directories(c.plot_dir);
    if (c.out_dir.empty()) c.out_dir = c.plot_dir;
  }
  if (!c.out_dir.empty()) std::filesystem::create_directories(c.out_dir);
  if (!c.tum_dir.empty()) std::filesystem::create_directories(c.tum_dir);
  spdlog::info("{} ({}): {} poses, {} landmarks, {} measurements; reference: {}", c.input.path,
               io::datasetFormatName(fmt), rec.steps.size(), rec.landmarkCount(),
               rec.measurementCount(), ref ? ref->kind : "none");
  if (ref)
    spdlog::info("{} of {} poses have a reference pose", ref->validCount(), rec.steps.size());

  std::vector<eval::EstimatorReport> reports;
  std::vector<replay::EstimatorRun> runs;
  for (const std::string& name : names) {
    spdlog::info("running {} ...", name);
    replay::EvaluationOptions evaluation;
    evaluation.estimator = c.estimator;
    evaluation.reference = ref;
    evaluation.align = align;
    runs.push_back(replay::runAndScore(rec, name, evaluation));
    reports.push_back(runs.back().report);
    for (const auto& [key, value] : output::workCounters(runs.back().report.work))
      spdlog::debug("{}: {} = {}", name, key, value);
  }
  std::string title = "Replay of " + c.input.path;
  if (ref)
    title += " (scored against " + ref->kind +
             (align == eval::AlignmentMode::kNone ? std::string()
                                                  : std::string(", aligned ") + c.align) +
             ")";
  std::cout << eval::formatTable(title, reports);

  {
    io::OutputBatch batch;  // the JSON, the CSVs and the TUM files appear together
    if (!c.json_path.empty()) {
      nlohmann::json j =
          output::replayJson(c.input.path, io::datasetFormatName(fmt), rec, ref, runs);
      addMrclamSettingsJson(mrclam, &j);  // the MRCLAM calibration used, if any
      output::writeJson(c.json_path, j);
    }
    if (!c.out_dir.empty()) output::writeReplayCsvs(c.out_dir, runs, ref);
    if (!c.tum_dir.empty()) {
      for (const auto& run : runs) output::writeTrajectoryTum(c.tum_dir, run);
      if (ref && !output::writeReferenceTum(c.tum_dir, rec, *ref))
        spdlog::info("--tum: the {} reference has no headings, so no reference.tum", ref->kind);
    }
    logWritten(batch.commit());
  }
  // The plots read the CSVs committed above.
  if (c.plot_dir.empty()) return kExitOk;
  std::string plot_title = "Replay of " + std::filesystem::path(c.input.path).filename().string();
  if (ref) plot_title += " vs " + ref->kind;
  std::vector<std::string> args = {"replay",   "--csv",       c.out_dir,
                                   "--out",    c.plot_dir,    "--title",
                                   plot_title, "--reference", ref ? ref->kind : "none"};
  // The graph formats have no times: t is the step index (docs/formats.md).
  if (fmt == io::DatasetFormat::kVictoriaIsam || fmt == io::DatasetFormat::kG2o)
    args.insert(args.end(), {"--time-label", "pose index (the graph has no times)"});
  for (const auto& run : runs) args.push_back(run.report.name);
  return runPlotScript(toolsDir(), args);
}

}  // namespace ocslam::app
