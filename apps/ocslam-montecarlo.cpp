// ocslam-montecarlo: the paper's Monte-Carlo simulations (Table I): M runs of a simulated
// scenario, every estimator on the same data of each run, multi-threaded and deterministic for
// a seed whatever the thread count.

#include <spdlog/spdlog.h>

#include <boost/program_options.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>

#include "ocslam/app/app_main.h"
#include "ocslam/app/options.h"
#include "ocslam/estimators/estimator_factory.h"
#include "ocslam/eval/report.h"
#include "ocslam/io/atomic_file.h"
#include "ocslam/replay/monte_carlo.h"
#include "ocslam/sim/simulator.h"

namespace po = boost::program_options;
using namespace ocslam;

namespace {

void writeCurves(const std::string& path, const replay::MonteCarloResult& mc,
                 const replay::MonteCarloEstimatorResult& e) {
  io::AtomicFile f(path);
  const auto pr = e.accumulator.positionRmse(), hr = e.accumulator.headingRmse(),
             ne = e.accumulator.poseNees(), lr = e.accumulator.landmarkRmse(),
             ln = e.accumulator.landmarkNees();
  f.stream() << "step,t,position_rmse_m,heading_rmse_rad,pose_nees,landmark_rmse_m,landmark_nees\n";
  char buf[256];
  for (std::size_t k = 0; k < pr.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", k,
                  k < mc.step_times.size() ? mc.step_times[k] : 0.0, pr[k], hr[k], ne[k], lr[k],
                  ln[k]);
    f.stream() << buf;
  }
  f.commit();
}

}  // namespace

int main(int argc, char** argv) {
  return app::runMain("ocslam-montecarlo", [&]() -> int {
    std::string scenario, filters, json_path, csv_dir;
    replay::MonteCarloOptions mc;
    int loops = -1;
    std::uint64_t map_seed = 1;
    po::options_description desc(
        "ocslam-montecarlo: Monte-Carlo study of the SLAM estimators on a simulated scenario\n\n"
        "Usage: ocslam-montecarlo --scenario table1 --runs M --seed S [--filters LIST]\n"
        "                         [--json OUT] [--threads T] [--csv-dir DIR]\n\n"
        "Options");
    desc.add_options()("help,h", "print this help")(
        "scenario", po::value(&scenario)->default_value("table1"),
        "table1 (Section VII-A: circle, 20 landmarks, range-bearing) or indoor (Section VIII-A "
        "shape)")("runs,m", po::value(&mc.runs)->default_value(50), "number of runs")(
        "seed,s", po::value(&mc.seed)->default_value(1),
        "study seed (run i uses a seed derived "
        "from it and i)")("map-seed", po::value(&map_seed)->default_value(1),
                          "seed of the fixed landmark map")(
        "loops", po::value(&loops), "loops of the trajectory (default: the scenario's)")(
        "filters,f", po::value(&filters)->default_value("all"),
        "estimators, comma separated (ideal-ekf std-ekf fej-ekf oc-ekf std-ukf oc-ukf full-ukf "
        "isam-like) or 'all' (without isam-like, the slow smoother: name it, 'all,isam-like')")(
        "threads,t",
        po::value(&mc.threads)
            ->default_value(static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))),
        "worker threads (results do not depend on it)")("json,j", po::value(&json_path),
                                                        "write the results as JSON")(
        "csv-dir", po::value(&csv_dir),
        "write per-step curves (RMSE over runs, mean NEES), one CSV per estimator")(
        "gate", po::bool_switch(&mc.estimator.gate), "chi-square gate on innovations")(
        "quiet,q", "print only the table");
    po::variables_map vm;
    if (!app::parseOptions(argc, argv, desc, &vm)) return app::kExitOk;
    if (vm.count("quiet")) spdlog::set_level(spdlog::level::warn);
    if (mc.runs < 1) throw app::UsageError("--runs must be at least 1");
    if (mc.threads < 1) throw app::UsageError("--threads must be at least 1");

    std::function<core::Recording(std::uint64_t)> simulate_run;
    std::string title;
    if (scenario == "table1") {
      sim::CircleScenario sc;
      sc.map_seed = map_seed;
      if (loops > 0) sc.loops = loops;
      simulate_run = [sc](std::uint64_t s) { return sim::simulate(sc, s); };
      title = "Range-and-bearing SLAM (Table I scenario)";
    } else if (scenario == "indoor") {
      sim::IndoorScenario sc;
      sc.map_seed = map_seed;
      if (loops > 0) sc.loops = loops;
      simulate_run = [sc](std::uint64_t s) { return sim::simulate(sc, s); };
      title = "Indoor corridor (Section VIII-A shape)";
    } else {
      throw app::UsageError("unknown --scenario '" + scenario + "' (expected table1 or indoor)");
    }
    const auto names = estimators::parseEstimatorList(filters, true);
    if (!csv_dir.empty()) std::filesystem::create_directories(csv_dir);
    int last_pct = -1;
    mc.progress = [&](int done, int total) {
      const int pct = 100 * done / total;
      if (pct / 10 != last_pct / 10 || done == total) {
        spdlog::info("{}/{} runs", done, total);
        last_pct = pct;
      }
    };
    spdlog::info("{}: {} runs, seed {}, {} threads, estimators: {}", scenario, mc.runs, mc.seed,
                 mc.threads, filters);
    const replay::MonteCarloResult result = replay::runMonteCarlo(simulate_run, names, mc);

    std::vector<eval::EstimatorReport> rows;
    for (const auto& e : result.estimators) {
      eval::EstimatorReport r;
      r.name = e.name;
      r.scored = true;
      r.errors = e.accumulator.summary();
      r.cpu_time_s = e.cpu_time_s;
      r.outliers_rejected = e.outliers_rejected;
      r.cholesky_jitters = e.cholesky_jitters;
      r.failed_runs = e.failed_runs;
      r.scored = e.accumulator.runs() > 0;
      rows.push_back(r);
    }
    char head[256];
    std::snprintf(head, sizeof head, "%s: %d Monte-Carlo runs, seed %llu (wall %.2f s)",
                  title.c_str(), result.runs, static_cast<unsigned long long>(mc.seed),
                  result.wall_time_s);
    std::cout << eval::formatTable(head, rows);

    if (!json_path.empty()) {
      nlohmann::json j;
      j["scenario"] = scenario;
      j["runs"] = result.runs;
      j["seed"] = mc.seed;
      j["map_seed"] = map_seed;
      j["reference"] = "truth";
      j["poses"] = result.step_times.size();
      j["wall_time_s"] = result.wall_time_s;
      j["threads"] = mc.threads;
      j["filters"] = nlohmann::json::array();
      for (const auto& r : rows) {
        nlohmann::json f = eval::toJson(r);
        f.erase("final_pose");
        f.erase("landmarks_mapped");
        f["cpu_time_per_run_s"] = r.cpu_time_s / result.runs;
        f["failed_runs"] = r.failed_runs;
        f.erase("failure");
        j["filters"].push_back(f);
      }
      // wall time and thread count vary between runs of the same study; everything else is
      // a function of the inputs and seed.
      io::writeFileAtomically(json_path, j.dump(2) + "\n");
    }
    if (!csv_dir.empty())
      for (const auto& e : result.estimators)
        writeCurves(csv_dir + "/" + e.name + "_curves.csv", result, e);
    return app::kExitOk;
  });
}
