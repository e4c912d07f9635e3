#include "ocslam/app/simulate_command.h"

#include <spdlog/spdlog.h>

#include "ocslam/app/app_main.h"
#include "ocslam/io/corner_log.h"
#include "ocslam/sim/simulator.h"

namespace ocslam::app {
namespace {

template <typename Scenario>
void applyCommonOptions(const SimulateCommand& c, Scenario* s) {
  if (c.loops) s->loops = *c.loops;
  if (c.landmarks) s->landmarks = *c.landmarks;
  if (c.map_seed) s->map_seed = *c.map_seed;
  if (c.dt) s->dt = *c.dt;
  if (!c.noise) s->noise = false;
}

}  // namespace

int runSimulate(const SimulateCommand& c) {
  if (c.scenario.empty() || c.out_path.empty())
    throw UsageError("--scenario and --out are required");
  core::Recording recording;
  if (c.scenario == "table1") {
    if (c.known) throw UsageError("--known applies to --scenario indoor only");
    sim::CircleScenario s;
    applyCommonOptions(c, &s);
    recording = sim::simulate(s, c.seed);
  } else if (c.scenario == "indoor") {
    sim::IndoorScenario s;
    applyCommonOptions(c, &s);
    if (c.known) s.known_landmarks = *c.known;
    recording = sim::simulate(s, c.seed);
  } else {
    throw UsageError("unknown scenario '" + c.scenario + "' (expected table1 or indoor)");
  }
  io::writeCornerLog(recording, c.out_path);
  spdlog::info("wrote {}: {} poses, {} measurements, {} landmarks ({} KNOWN)", c.out_path,
               recording.steps.size(), recording.measurementCount(),
               recording.truth_landmarks.size(), recording.known.size());
  return kExitOk;
}

}  // namespace ocslam::app
