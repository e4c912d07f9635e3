// ocslam-replay: replays a recording through the listed estimators and prints a table like the
// paper's Tables I/III (estimators as columns), with JSON and per-step CSV beside it.

#include <spdlog/spdlog.h>

#include <boost/program_options.hpp>
#include <filesystem>
#include <iostream>

#include "ocslam/app/app_main.h"
#include "ocslam/estimators/estimator_factory.h"
#include "ocslam/io/atomic_file.h"
#include "ocslam/io/corner_log.h"
#include "ocslam/replay/evaluation.h"

namespace po = boost::program_options;
using namespace ocslam;

int main(int argc, char** argv) {
  return app::runMain("ocslam-replay", [&]() -> int {
    std::string input, filters, json_path, out_dir;
    estimators::EstimatorOptions est_opt;
    po::options_description desc(
        "ocslam-replay: replay a recording through SLAM estimators and score them\n\n"
        "Usage: ocslam-replay --input FILE [--filters LIST] [--json OUT] [--out-dir DIR]\n\n"
        "Options");
    desc.add_options()("help,h", "print this help")(
        "input,i", po::value(&input), "recording to replay (corner-log 1)")(
        "filters,f", po::value(&filters)->default_value("all"),
        "estimators, comma separated: ideal-ekf std-ekf fej-ekf oc-ekf std-ukf oc-ukf full-ukf, "
        "or 'all' (every one the input supports; ideal-ekf needs TRUTH lines)")(
        "json,j", po::value(&json_path), "write the results as JSON to this file")(
        "out-dir,o", po::value(&out_dir),
        "write per-step robot estimates and covariances, one CSV per estimator, to this folder")(
        "gate", po::bool_switch(&est_opt.gate), "reject outliers by a chi-square Mahalanobis gate")(
        "gate-probability", po::value(&est_opt.gate_probability)->default_value(0.997),
        "probability of the gate's chi-square quantile")(
        "quiet,q", "print only the table");
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, desc), vm);
    po::notify(vm);
    if (vm.count("help")) {
      std::cout << desc << "\n";
      return app::kExitOk;
    }
    if (input.empty()) throw app::UsageError("--input is required");
    if (vm.count("quiet")) spdlog::set_level(spdlog::level::warn);
    io::registerInputPath(input);

    const core::Recording rec = io::loadCornerLog(input);
    const auto names = estimators::parseEstimatorList(filters, rec.hasTruth());
    if (!out_dir.empty()) std::filesystem::create_directories(out_dir);
    spdlog::info("{}: {} poses, {} landmarks, {} measurements{}", input, rec.steps.size(),
                 rec.landmarkCount(), rec.measurementCount(), rec.hasTruth() ? ", with truth" : "");

    std::vector<eval::EstimatorReport> reports;
    std::vector<replay::EstimatorRun> runs;
    for (const std::string& name : names) {
      spdlog::info("running {} ...", name);
      runs.push_back(replay::runAndScore(rec, name, est_opt));
      reports.push_back(runs.back().report);
    }
    std::cout << eval::formatTable(
        std::string("Replay of ") + input + (rec.hasTruth() ? " (scored against TRUTH)" : ""),
        reports);

    if (!json_path.empty()) {
      nlohmann::json j;
      j["input"] = input;
      j["reference"] = rec.hasTruth() ? nlohmann::json("truth") : nlohmann::json(nullptr);
      j["poses"] = rec.steps.size();
      j["landmarks"] = rec.landmarkCount();
      j["measurements"] = rec.measurementCount();
      j["filters"] = nlohmann::json::array();
      for (const auto& r : reports) j["filters"].push_back(eval::toJson(r));
      io::writeFileAtomically(json_path, j.dump(2) + "\n");
    }
    if (!out_dir.empty())
      for (const auto& run : runs)
        replay::writeTrajectoryCsv(out_dir + "/" + run.report.name + ".csv", run, rec);
    return app::kExitOk;
  });
}
