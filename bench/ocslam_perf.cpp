// ocslam-perf: the dataset and scaling benchmarks side by side in one run, one table with ratios.
//
//   1. Victoria Park (iSAM graph, perf_victoria): estimator-loop thread CPU time of every
//      constant-size estimator beside the O(n^2) lower bound, the UKF / Std-EKF ratios, and what
//      replay()'s per-step clock reads add.
//   2. Scaling (perf_scaling): synthetic states with M landmarks (n = 3 + 2M): time per
//      propagation and per update, fitted exponents against n, and the full-state UKF over the
//      Std-UKF at every M its time budget reaches.
//   3. Peak memory (perf_memory): a child process replays Victoria Park through every estimator
//      and reports getrusage's ru_maxrss; its full-state UKF time is the Victoria Park figure of
//      that estimator.
//
// This file parses the options (perf_options.h), runs the sections, prints them in order and
// writes --json (perf_json).

#include <boost/program_options.hpp>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "ocslam/app/app_main.h"
#include "ocslam/output/version.h"
#include "perf_common.h"
#include "perf_json.h"
#include "perf_memory.h"
#include "perf_options.h"
#include "perf_scaling.h"
#include "perf_victoria.h"

namespace po = boost::program_options;
using namespace ocslam;

namespace {

std::vector<int> parseIntList(const std::string& s) {
  std::vector<int> out;
  std::string t = s;
  for (char& c : t)
    if (c == ',') c = ' ';
  std::istringstream in(t);
  int v;
  while (in >> v) {
    if (v <= 0) throw app::UsageError("landmark counts must be positive");
    out.push_back(v);
  }
  if (!in.eof() || out.empty()) throw app::UsageError("bad landmark list '" + s + "'");
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  return app::runMain("ocslam-perf", [&]() -> int {
    perf::Options opt;
    opt.dataset = perf::victoriaParkPath();
    std::string landmarks = "50,100,200,400,800,1600";
    po::options_description desc(
        "ocslam-perf: dataset and scaling benchmarks of the SLAM estimators, side by side in one "
        "run\n\n"
        "Usage: ocslam-perf [options]\n\n"
        "Prints one table: (1) Victoria Park estimator-loop CPU time of every estimator beside "
        "the O(n^2)\nlower bound (the bare rank-2 covariance downdates at the real state sizes) "
        "and the UKF / Std-EKF\nratios; (2) time per propagation and per update at M landmarks, "
        "fitted exponents and the\nfull-state UKF over the Std-UKF; (3) the peak memory of a full "
        "Victoria Park replay of all\nestimators, in a fresh child process. Times are thread CPU "
        "time; ratios come from the same run.\n\n"
        "Options");
    desc.add_options()("help,h", "print this help")("version", "print the version and exit")(
        "json", po::value(&opt.json), "also write the figures as JSON to this file")(
        "dataset", po::value(&opt.dataset),
        "Victoria Park graph (default $OCSLAM_DATASETS/victoria_park_isam/victoria_park.txt)")(
        "rounds", po::value(&opt.rounds)->default_value(opt.rounds),
        "interleaved rounds of the Victoria Park timings (medians are reported)")(
        "scaling-rounds", po::value(&opt.scaling_rounds)->default_value(opt.scaling_rounds),
        "interleaved rounds of the scaling timings")(
        "landmarks", po::value(&landmarks)->default_value(landmarks),
        "landmark counts M of the scaling study, comma separated")(
        "batch", po::value(&opt.batch_s)->default_value(opt.batch_s, "0.04"),
        "seconds of calls per scaling sample")(
        "full-ukf-budget", po::value(&opt.full_budget_s)->default_value(opt.full_budget_s),
        "seconds the full-state UKF may spend in the scaling study")(
        "vp-full-ukf-budget", po::value(&opt.vp_full_budget_s)->default_value(opt.vp_full_budget_s),
        "seconds the full-state UKF may spend on Victoria Park (stopped there if it has not "
        "finished)")("no-vp-full-ukf", "leave the full-state UKF out of the Victoria Park replay")(
        "skip-victoria", "leave out section 1")("skip-scaling", "leave out section 2")(
        "skip-memory", "leave out section 3 (and the Victoria Park full-state UKF)");
    po::options_description hidden;
    hidden.add_options()("memory-child", "internal: run section 3's child");
    po::options_description all;
    all.add(desc).add(hidden);
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, all), vm);
    po::notify(vm);
    if (vm.count("help")) {
      std::cout << desc << "\n";
      return app::kExitOk;
    }
    if (vm.count("version")) {
      std::cout << "ocslam-perf " << output::version() << "\n";
      return app::kExitOk;
    }
    opt.landmarks = parseIntList(landmarks);
    opt.vp_full = !vm.count("no-vp-full-ukf");
    opt.victoria = !vm.count("skip-victoria");
    opt.scaling = !vm.count("skip-scaling");
    opt.memory = !vm.count("skip-memory");
    if (opt.rounds < 1 || opt.scaling_rounds < 1) throw app::UsageError("rounds must be >= 1");
    if (vm.count("memory-child")) return perf::memoryChild(opt);

    perf::MemoryReport mem;
    if (opt.memory) {
      std::fprintf(stderr, "peak memory: replaying Victoria Park in a child process ...\n");
      mem = perf::runMemoryChild(opt);
    }
    perf::VictoriaResult vic;
    if (opt.victoria) {
      std::fprintf(stderr, "Victoria Park: %d rounds ...\n", opt.rounds);
      vic = perf::runVictoria(opt);
    }
    std::vector<perf::ScalingPoint> sc;
    if (opt.scaling) sc = perf::runScaling(opt);

    std::printf(
        "ocslam-perf: thread CPU time (CLOCK_THREAD_CPUTIME_ID); every ratio from this "
        "run\n");
    if (opt.victoria) perf::printVictoria(vic, mem, opt);
    if (opt.scaling) perf::printScaling(sc, opt);
    if (opt.memory) perf::printMemory(mem);
    if (!opt.json.empty()) perf::writeJson(opt.json, vic, mem, sc, opt);
    return app::kExitOk;
  });
}
