#include "ocslam/app/convert_command.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>

#include "ocslam/app/app_main.h"
#include "ocslam/core/input_error.h"
#include "ocslam/io/atomic_file.h"
#include "ocslam/io/corner_log.h"
#include "ocslam/io/g2o.h"
#include "ocslam/io/map_reference.h"

namespace ocslam::app {
namespace {

/// The estimates of a MAP reference as g2o vertices; the reference must be this recording's
/// (one POSE per step at the step's time, or more with --max-poses; every observed landmark).
void useReference(const core::Recording& rec, const ConvertCommand& c, io::G2oWriteOptions* g2o) {
  io::registerInputPath(c.reference_path);
  const io::MapReference ref = io::loadMapReference(c.reference_path);
  const bool truncated = c.input.max_poses > 0;
  if (ref.poses.size() < rec.steps.size() || (!truncated && ref.poses.size() != rec.steps.size()))
    throw core::InputError(c.reference_path, 0,
                           "expected " + std::to_string(rec.steps.size()) +
                               " POSE records (one per step of the input" +
                               (truncated ? ", or more" : "") + "), found " +
                               std::to_string(ref.poses.size()));
  for (std::size_t k = 0; k < rec.steps.size(); ++k) {
    const double t = rec.steps[k].t, tr = ref.poses[k].t;
    if (std::abs(tr - t) > 1e-9 * std::max(1.0, std::abs(t))) {
      char text[160];
      std::snprintf(text, sizeof text,
                    "expected POSE t = %.10g (step %zu of the input), found %.10g", t, k, tr);
      throw core::InputError(c.reference_path, ref.poses[k].line,
                             std::string(text) + ": the reference belongs to another recording");
    }
    g2o->poses.push_back(ref.poses[k].x);
  }
  for (const core::Step& s : rec.steps)
    for (const core::Observation& o : s.observations) {
      const auto l = ref.landmarks.find(o.landmark_id);
      if (l == ref.landmarks.end())
        throw core::InputError(c.reference_path, 0,
                               "expected a LANDMARK record for landmark " +
                                   std::to_string(o.landmark_id) +
                                   ", which the input observes: the reference belongs to "
                                   "another recording");
      g2o->landmarks[o.landmark_id] = l->second.p;
    }
  g2o->vertices = io::G2oVertices::kEstimates;
  g2o->comment = "vertex estimates from the MAP reference " + c.reference_path.substr(0, 200);
}

}  // namespace

int runConvert(const ConvertCommand& c) {
  if (c.to != "g2o" && c.to != "corner-log")
    throw UsageError("--to must be g2o or corner-log, found '" + c.to + "'");
  if (c.vertices != "dead-reckoning" && c.vertices != "truth")
    throw UsageError("--vertices must be dead-reckoning or truth, found '" + c.vertices + "'");
  if (c.to == "corner-log" && (!c.reference_path.empty() || c.vertices != "dead-reckoning"))
    throw UsageError("--reference and --vertices apply to --to g2o only");
  if (!c.reference_path.empty() && c.vertices != "dead-reckoning")
    throw UsageError("--reference puts the vertices at its estimates; --vertices cannot be given");

  const io::DatasetFormat format = inputFormat(c.input);
  if (format == io::DatasetFormat::kVictoriaRaw && c.to == "g2o")
    throw UsageError(
        "victoria-raw has no landmark correspondences; g2o needs known landmark ids (convert "
        "the victoria-isam graph instead)");
  spdlog::info("loading {} ({})", c.input.path, io::datasetFormatName(format));
  const core::Recording rec = loadInput(c.input, format).recording;

  if (c.to == "corner-log") {
    // The corner log holds exactly one pair of models; anything else would change the meaning.
    if (rec.motion->name() != "unicycle" || rec.measurement->name() != "range-bearing")
      throw UsageError(
          "corner-log output needs unicycle odometry and range-bearing "
          "measurements (the corner log's models); this recording has " +
          rec.motion->name() + " odometry and " + rec.measurement->name() +
          " measurements: convert it with --to g2o instead");
    io::writeCornerLog(rec, c.out_path);
  } else {
    io::G2oWriteOptions g2o;
    g2o.lateral_sigma = c.lateral_sigma;
    if (!c.reference_path.empty())
      useReference(rec, c, &g2o);
    else if (c.vertices == "truth")
      g2o.vertices = io::G2oVertices::kTruth;
    if (g2o.vertices == io::G2oVertices::kTruth && !rec.hasTruth())
      throw UsageError("--vertices truth: the recording has no truth");
    io::writeG2o(rec, c.out_path, g2o);
  }
  std::printf("wrote %s (%s): %zu poses, %zu landmarks, %zu odometry edges, %zu measurements\n",
              c.out_path.c_str(), c.to.c_str(), rec.steps.size(), rec.landmarkCount(),
              rec.steps.size() - 1, rec.measurementCount());
  std::fflush(stdout);
  return kExitOk;
}

}  // namespace ocslam::app
