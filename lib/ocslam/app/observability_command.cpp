#include "ocslam/app/observability_command.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "ocslam/app/app_main.h"
#include "ocslam/io/atomic_file.h"
#include "ocslam/output/observability_files.h"
#include "ocslam/output/replay_files.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/replay/observability_study.h"

namespace ocslam::app {

std::vector<int> parseSteps(const std::string& list) {
  std::string s = list;
  std::replace(s.begin(), s.end(), ',', ' ');
  std::istringstream in(s);
  std::vector<int> out;
  std::string tok;
  while (in >> tok) {
    std::size_t used = 0;
    int k = -1;
    try {
      k = std::stoi(tok, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != tok.size() || k < 0)
      throw UsageError("--steps: '" + tok + "' is not a step index (integer >= 0)");
    out.push_back(k);
  }
  return out;
}

int runObservability(const ObservabilityCommand& c) {
  if (c.every < 0) throw UsageError("--every must be >= 0");
  if (!(c.tolerance > 0.0 && c.tolerance < 1.0)) throw UsageError("--tolerance must be in (0, 1)");
  const core::Recording rec = loadInput(c.input, inputFormat(c.input)).recording;
  const auto names = registry::parseEstimatorList(c.filters, rec.hasTruth());
  std::vector<int> steps;
  try {
    steps =
        replay::reportSteps(parseSteps(c.steps), c.every, static_cast<int>(rec.steps.size()) - 1);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--steps: ") + e.what());
  }
  std::printf("%-10s %8s %6s  %-44s %-12s %s\n", "estimator", "step", "null",
              "smallest relative singular values", "angle (rad)", "weakest-3 angle");
  std::vector<replay::ObservabilityRow> rows;
  for (const std::string& name : names) {
    if (!replay::estimatorLogsJacobians(name)) {
      spdlog::warn("{} logs no Jacobians for (54); skipped (docs/observability.md)", name);
      continue;
    }
    spdlog::info("running {} ...", name);
    for (const auto& r : replay::observabilityStudy(rec, {name}, steps, c.tolerance)) {
      rows.push_back(r);
      if (!r.failure.empty()) {
        std::printf("%-10s %8d %6s  failed: %s\n", name.c_str(), r.step, "-", r.failure.c_str());
        spdlog::warn("{}: {}", name, r.failure);
        continue;
      }
      char buf[256];
      std::snprintf(buf, sizeof buf, "%.2e %.2e %.2e %.2e", r.smallestAt(4), r.smallestAt(3),
                    r.smallestAt(2), r.smallestAt(1));
      std::printf("%-10s %8d %6d  %-44s %-12s %s\n", name.c_str(), r.step, r.nullspace_dim, buf,
                  output::angleText(r.angle_to_true_rad, "-").c_str(),
                  output::angleText(r.weakest3_angle_to_true_rad, "-").c_str());
      std::fflush(stdout);
    }
  }
  io::OutputBatch batch;  // the CSV and the JSON appear together
  if (!c.csv_path.empty()) io::writeFileAtomically(c.csv_path, output::observabilityCsv(rows));
  if (!c.json_path.empty())
    output::writeJson(c.json_path, output::observabilityJson(c.input.path, rec, c.tolerance, rows));
  logWritten(batch.commit());
  return kExitOk;
}

}  // namespace ocslam::app
