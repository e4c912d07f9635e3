#include "ocslam/app/map_command.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>

#include "ocslam/app/app_main.h"
#include "ocslam/eval/reference_error.h"
#include "ocslam/io/atomic_file.h"
#include "ocslam/output/map_files.h"
#include "ocslam/output/map_reference_writer.h"
#include "ocslam/output/replay_files.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/replay/map_initial_guess.h"

namespace ocslam::app {
namespace {

bool isEstimator(const std::string& name) {
  const auto& names = registry::estimatorNames();
  return std::find(names.begin(), names.end(), name) != names.end();
}

void printSummary(const MapCommand& c, io::DatasetFormat format, const batch::MapResult& result) {
  const batch::MapSummary& s = result.summary;
  std::cout << s.brief_report << "\n";
  std::printf("input             %s (%s)\n", c.input.path.c_str(), io::datasetFormatName(format));
  std::printf("poses, landmarks  %zu, %zu\n", result.poses.size(), result.landmarks.size());
  std::printf("factors           %d odometry, %d measurement, %d known-landmark priors\n",
              s.odometry_factors, s.measurement_factors, s.known_priors);
  std::printf("gauge             %s\n",
              s.first_pose_fixed ? "first pose held constant" : "START prior");
  std::printf("solver            %s, init %s\n", s.solver.c_str(), s.init.c_str());
  for (const std::string& r : s.init_rejected) std::printf("  init rejected   %s\n", r.c_str());
  std::printf("iterations        %d\n", s.iterations);
  if (s.stages.size() > 1)
    for (std::size_t i = 0; i < s.stages.size(); ++i)
      std::printf("  stage %zu          lateral sigma %g: %d iterations, cost %.6g -> %.10g\n", i,
                  s.stages[i].lateral_sigma, s.stages[i].iterations, s.stages[i].initial_cost,
                  s.stages[i].final_cost);
  std::printf("initial cost      %.10g\n", s.initial_cost);
  std::printf("final cost        %.10g\n", s.final_cost);
  std::printf("residuals, free   %d, %d\n", s.residuals, s.free_variables);
  std::printf("normalised chi2   %.6f\n", s.normalizedChi2());
  std::printf("wall time         %.3f s solve, %.3f s init%s\n", s.solver_time_s, s.init_time_s,
              result.has_covariance
                  ? (", " + std::to_string(s.covariance_time_s) + " s covariance").c_str()
                  : "");
  if (!result.poses.empty()) {
    const batch::MapPose& last = result.poses.back();
    std::printf("final pose        t %.10g  (%.6f, %.6f, %.6f)\n", last.t, last.x(0), last.x(1),
                last.x(2));
  }
  std::fflush(stdout);
}

}  // namespace

void resolveMapOptions(MapCommand* c) {
  batch::MapOptions& opt = c->map;
  const auto solver = batch::linearSolverFromName(c->solver);
  if (!solver) throw UsageError("unknown --solver '" + c->solver + "'");
  opt.solver = *solver;
  if (c->robust_loss == "huber")
    opt.robust_loss = true;
  else if (c->robust_loss != "none")
    throw UsageError("unknown --robust-loss '" + c->robust_loss + "' (none or huber)");
  if (!(opt.robust_scale > 0)) throw UsageError("--robust-scale must be positive");
  if (opt.max_iterations < 0) throw UsageError("--max-iterations must be >= 0");
  if (opt.num_threads < 1) throw UsageError("--threads must be >= 1");
  if (c->init == "dead-reckoning") {
    opt.init = batch::Initialization::kDeadReckoning;
  } else {
    if (!isEstimator(c->init)) throw UsageError("unknown --init '" + c->init + "'");
    opt.init_estimator = c->init;
  }
  opt.init_fallbacks.clear();
  if (c->init_fallback == "none") return;
  std::string list = c->init_fallback;
  std::replace(list.begin(), list.end(), ',', ' ');
  std::istringstream names_in(list);
  for (std::string name; names_in >> name;) {
    if (name != "dead-reckoning" && !isEstimator(name))
      throw UsageError("unknown --init-fallback '" + name + "'");
    opt.init_fallbacks.push_back(name);
  }
}

int runMap(MapCommand c) {
  resolveMapOptions(&c);
  batch::MapOptions& opt = c.map;
  // Format detection and loading are io::dataset's (the one place that guesses formats).
  const io::DatasetFormat format = inputFormat(c.input);
  if (format == io::DatasetFormat::kVictoriaRaw)
    throw UsageError(
        "victoria-raw has no landmark correspondences; the batch MAP needs known ids "
        "(use the victoria-isam graph)");
  spdlog::info("loading {} ({})", c.input.path, io::datasetFormatName(format));
  MrclamSettings mrclam;
  const core::Recording rec = loadInput(c.input, format, &mrclam).recording;
  spdlog::info("{} poses, {} landmarks, {} measurements; motion {}, measurement {}",
               rec.steps.size(), rec.landmarkCount(), rec.measurementCount(), rec.motion->name(),
               rec.measurement->name());
  spdlog::info("initial guess: {}; solving with {} ...", c.init, c.solver);
  opt.on_iteration = [](const batch::IterationInfo& it) {
    spdlog::debug("stage {} iteration {:4d}  cost {:.6e}  change {:.3e}  |g| {:.3e}  {:.2f} s",
                  it.stage, it.iteration, it.cost, it.cost_change, it.gradient_max_norm,
                  it.cumulative_time_s);
  };
  batch::MapResult result;
  try {
    result = replay::solveMapFromGuesses(rec, opt);
  } catch (const batch::InitialGuessError& e) {
    spdlog::error("{}; nothing written", e.what());
    return kExitFailure;
  }
  for (const std::string& r : result.summary.init_rejected)
    spdlog::warn("initial guess rejected, {}; fell back", r);
  printSummary(c, format, result);
  if (!result.summary.usable) {
    spdlog::error("Ceres reports the solution as not usable; nothing written");
    return kExitFailure;
  }
  if (!result.summary.converged)
    spdlog::warn("Ceres did not report convergence (see the report above)");
  // The reference's own error, when the recording has truth (docs/map.md).
  std::optional<eval::ReferenceTruthError> truth_error;
  if (rec.hasTruth()) {
    std::vector<core::Pose2> poses;
    for (const batch::MapPose& p : result.poses) poses.push_back(p.x);
    truth_error = eval::referenceTruthError(rec, poses, result.landmarks);
    std::printf("truth error       %s\n", output::referenceTruthErrorComment(*truth_error).c_str());
    std::fflush(stdout);
  }
  io::OutputBatch batch;  // the reference and the JSON appear together
  if (!c.out_path.empty())
    output::writeMapReference(
        result, c.out_path,
        truth_error ? output::referenceTruthErrorComment(*truth_error) : std::string());
  if (!c.json_path.empty()) {
    nlohmann::json j =
        output::mapJson(c.input.path, io::datasetFormatName(format), result, truth_error);
    addMrclamSettingsJson(mrclam, &j);  // the MRCLAM calibration used, if any
    output::writeJson(c.json_path, j);
  }
  logWritten(batch.commit());
  return kExitOk;
}

}  // namespace ocslam::app
