// ocslam-simulate: writes a simulated corner-log recording (docs/simulation.md).
//
//   ocslam-simulate --scenario table1|indoor --seed S --out FILE [--loops N] [--landmarks M]
//                   [--known K] [--map-seed S] [--dt T] [--no-noise]
//
// Exit status: 0 written, 2 bad options or input, 1 any other failure (e.g. cannot write).

#include <boost/program_options.hpp>
#include <cstdint>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>

#include "ocslam/io/corner_log.h"
#include "ocslam/core/input_error.h"
#include "ocslam/sim/simulator.h"

namespace po = boost::program_options;

namespace {

constexpr int kExitBadOptions = 2;

const char* kUsage =
    "Usage: ocslam-simulate --scenario table1|indoor --out FILE [options]\n"
    "Writes a simulated recording in the corner-log 1 format.\n"
    "  table1: the paper's Section VII-A / Table I circle (10 loops, 20 landmarks)\n"
    "  indoor: shaped like Section VIII-A (11 loops of a 20 m square, 63 corners, 20 KNOWN)\n";

template <typename Scenario>
void applyCommonOptions(const po::variables_map& vm, Scenario* s) {
  if (vm.count("loops")) s->loops = vm["loops"].as<int>();
  if (vm.count("landmarks")) s->landmarks = vm["landmarks"].as<int>();
  if (vm.count("map-seed")) s->map_seed = vm["map-seed"].as<std::uint64_t>();
  if (vm.count("dt")) s->dt = vm["dt"].as<double>();
  if (vm.count("no-noise")) s->noise = false;
}

}  // namespace

int main(int argc, char** argv) {
  po::options_description options("Options");
  // clang-format off
  options.add_options()
      ("help,h", "print this help and exit")
      ("scenario", po::value<std::string>(), "table1 (Section VII-A circle) or indoor (Section VIII-A square)")
      ("seed", po::value<std::uint64_t>()->default_value(1), "noise seed")
      ("out", po::value<std::string>(), "output corner-log file (written atomically)")
      ("loops", po::value<int>(), "loops (default: table1 10, indoor 11)")
      ("landmarks", po::value<int>(), "number of landmarks (default: table1 20, indoor 63)")
      ("known", po::value<int>(), "indoor only: number of KNOWN corners (default 20)")
      ("map-seed", po::value<std::uint64_t>(), "seed of the landmark map (default 1)")
      ("dt", po::value<double>(), "seconds between poses (default 1)")
      ("no-noise", "exact odometry and measurements (the noise sigmas are still written)");
  // clang-format on

  po::variables_map vm;
  try {
    po::store(po::parse_command_line(argc, argv, options), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    std::cerr << "ocslam-simulate: " << e.what() << "\n" << kUsage << "Try --help.\n";
    return kExitBadOptions;
  }
  if (vm.count("help")) {
    std::cout << kUsage << options;
    return 0;
  }
  if (!vm.count("scenario") || !vm.count("out")) {
    std::cerr << "ocslam-simulate: --scenario and --out are required\n" << kUsage;
    return kExitBadOptions;
  }
  const std::string scenario = vm["scenario"].as<std::string>();
  const std::string out = vm["out"].as<std::string>();
  const std::uint64_t seed = vm["seed"].as<std::uint64_t>();

  try {
    ocslam::core::Recording recording;
    if (scenario == "table1") {
      if (vm.count("known")) {
        std::cerr << "ocslam-simulate: --known applies to --scenario indoor only\n";
        return kExitBadOptions;
      }
      ocslam::sim::CircleScenario s;
      applyCommonOptions(vm, &s);
      recording = ocslam::sim::simulate(s, seed);
    } else if (scenario == "indoor") {
      ocslam::sim::IndoorScenario s;
      applyCommonOptions(vm, &s);
      if (vm.count("known")) s.known_landmarks = vm["known"].as<int>();
      recording = ocslam::sim::simulate(s, seed);
    } else {
      std::cerr << "ocslam-simulate: unknown scenario '" << scenario
                << "' (expected table1 or indoor)\n";
      return kExitBadOptions;
    }
    ocslam::io::writeCornerLog(recording, out);
    std::cout << "wrote " << out << ": " << recording.steps.size() << " poses, "
              << recording.measurementCount() << " measurements, "
              << recording.truth_landmarks.size() << " landmarks (" << recording.known.size()
              << " KNOWN)\n";
  } catch (const ocslam::core::InputError& e) {
    std::cerr << e.what() << "\n";
    return ocslam::core::kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "ocslam-simulate: " << e.what() << "\n";
    return kExitBadOptions;
  } catch (const std::exception& e) {
    std::cerr << "ocslam-simulate: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
