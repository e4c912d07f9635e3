// ocslam-map: batch MAP estimate of a whole recording (Ceres), the reference the filters are
// scored against (the paper's Section VIII-A); writes it as an ocslam-reference file.

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>

#include "ocslam/app/app_main.h"
#include "ocslam/app/options.h"
#include "ocslam/batch/map_problem.h"
#include "ocslam/replay/map_initial_guess.h"
#include "ocslam/batch/map_reference.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/io/atomic_file.h"
#include "ocslam/io/dataset.h"
#include "ocslam/core/input_error.h"

namespace po = boost::program_options;
using namespace ocslam;

int main(int argc, char** argv) {
  return app::runMain("ocslam-map", [&]() -> int {
    std::string input, format_name, noise_name, out, solver_name, init, init_fallback, robust;
    int robot = 1, max_poses = -1;
    batch::MapOptions opt;
    po::options_description desc(
        "ocslam-map: batch MAP estimate (Ceres) of a recording with known correspondences,\n"
        "written as an ocslam-reference file (docs/map.md)\n\n"
        "Usage: ocslam-map --input FILE [--format F] [--out REF] [options]\n\n"
        "Options");
    desc.add_options()("help,h", "print this help")(
        "input,i", po::value(&input),
        "recording: a corner log, a Victoria Park graph file or an MRCLAM folder")(
        "format", po::value(&format_name),
        "corner-log | victoria-isam | mrclam (default: detected from the input)")(
        "noise", po::value(&noise_name)->default_value("covariance"),
        "victoria-isam noise matrices: covariance | sqrt-information")(
        "robot", po::value(&robot)->default_value(1), "mrclam: robot 1..5")(
        "out,o", po::value(&out), "write the reference to this file (default: summary only)")(
        "covariance", po::bool_switch(&opt.compute_covariance),
        "also compute and write marginal covariances (ceres::Covariance)")(
        "solver", po::value(&solver_name)->default_value("sparse-normal-cholesky"),
        "sparse-normal-cholesky | sparse-schur (landmarks eliminated first)")(
        "init", po::value(&init)->default_value("oc-ekf"),
        "initial guess: dead-reckoning or an estimator name (oc-ekf, std-ekf, fej-ekf, ...)")(
        "init-fallback", po::value(&init_fallback)->default_value("oc-ukf,dead-reckoning"),
        "guesses tried in order when the --init filter's run fails its health checks or is "
        "not finite (comma list; none: fail instead)")("robust-loss",
                                                       po::value(&robust)->default_value("none"),
                                                       "none | huber (on the measurement factors)")(
        "robust-scale", po::value(&opt.robust_scale)->default_value(1.0),
        "scale of the robust loss, in sigmas")(
        "max-iterations", po::value(&opt.max_iterations)->default_value(opt.max_iterations),
        "Levenberg-Marquardt iteration limit")("max-poses",
                                               po::value(&max_poses)->default_value(-1),
                                               "use only the first N poses (-1: all)")(
        "threads", po::value(&opt.num_threads)->default_value(1), "Ceres threads")(
        "quiet,q", "no progress messages");
    po::variables_map vm;
    if (!app::parseOptions(argc, argv, desc, &vm)) return app::kExitOk;
    if (input.empty()) throw app::UsageError("--input is required");
    spdlog::set_default_logger(spdlog::stderr_color_mt("ocslam-map"));
    if (vm.count("quiet")) spdlog::set_level(spdlog::level::warn);

    const auto solver = batch::linearSolverFromName(solver_name);
    if (!solver) throw app::UsageError("unknown --solver '" + solver_name + "'");
    opt.solver = *solver;
    const auto noise = io::noiseFormatFromName(noise_name);
    if (!noise) throw app::UsageError("unknown --noise '" + noise_name + "'");
    if (robust == "huber") {
      opt.robust_loss = true;
    } else if (robust != "none") {
      throw app::UsageError("unknown --robust-loss '" + robust + "' (none or huber)");
    }
    if (!(opt.robust_scale > 0)) throw app::UsageError("--robust-scale must be positive");
    if (opt.max_iterations < 0) throw app::UsageError("--max-iterations must be >= 0");
    if (opt.num_threads < 1) throw app::UsageError("--threads must be >= 1");
    if (max_poses == 0 || max_poses < -1) throw app::UsageError("--max-poses must be >= 1");
    if (init == "dead-reckoning") {
      opt.init = batch::Initialization::kDeadReckoning;
    } else {
      const auto& names = registry::estimatorNames();
      if (std::find(names.begin(), names.end(), init) == names.end())
        throw app::UsageError("unknown --init '" + init + "'");
      opt.init_estimator = init;
    }
    opt.init_fallbacks.clear();
    if (init_fallback != "none") {
      std::string list = init_fallback;
      std::replace(list.begin(), list.end(), ',', ' ');
      std::istringstream names_in(list);
      for (std::string name; names_in >> name;) {
        const auto& names = registry::estimatorNames();
        if (name != "dead-reckoning" && std::find(names.begin(), names.end(), name) == names.end())
          throw app::UsageError("unknown --init-fallback '" + name + "'");
        opt.init_fallbacks.push_back(name);
      }
    }
    // Format detection and loading are io::dataset's (the one place that guesses formats).
    const io::DatasetFormat format = vm.count("format") ? io::datasetFormatFromName(format_name)
                                                        : io::detectDatasetFormat(input);
    if (format == io::DatasetFormat::kVictoriaRaw)
      throw app::UsageError(
          "victoria-raw has no landmark correspondences; the batch MAP needs known ids "
          "(use the victoria-isam graph)");
    io::registerInputPath(input);
    io::DatasetOptions data_opt;
    data_opt.victoria_graph.noise = *noise;
    data_opt.victoria_graph.max_poses = max_poses;
    data_opt.mrclam.robot = robot;
    data_opt.mrclam.max_poses = max_poses;
    spdlog::info("loading {} ({})", input, io::datasetFormatName(format));
    core::Recording rec = io::loadDataset(input, format, data_opt).recording;
    rec = batch::firstSteps(rec, max_poses);  // the corner log has no max_poses of its own
    spdlog::info("{} poses, {} landmarks, {} measurements; motion {}, measurement {}",
                 rec.steps.size(), rec.landmarkCount(), rec.measurementCount(), rec.motion->name(),
                 rec.measurement->name());
    spdlog::info("initial guess: {}; solving with {} ...", init, solver_name);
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
      return app::kExitFailure;
    }
    const batch::MapSummary& s = result.summary;
    for (const std::string& r : s.init_rejected)
      spdlog::warn("initial guess rejected, {}; fell back", r);

    std::cout << s.brief_report << "\n";
    std::printf("input             %s (%s)\n", input.c_str(), io::datasetFormatName(format));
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
    if (!s.usable) {
      spdlog::error("Ceres reports the solution as not usable; nothing written");
      return app::kExitFailure;
    }
    if (!s.converged) spdlog::warn("Ceres did not report convergence (see the report above)");
    if (!out.empty()) {
      batch::writeMapReference(result, out);
      spdlog::info("wrote {}", out);
    }
    return app::kExitOk;
  });
}
