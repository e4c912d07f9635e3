#include "ocslam/replay/reference_selection.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "ocslam/core/input_error.h"
#include "ocslam/io/map_reference.h"
#include "ocslam/io/position_fixes.h"

namespace ocslam::replay {
namespace {

// The landmark ids to score for --landmarks (empty: all): known, unknown (every landmark that is
// not KNOWN), all, or auto (known for a MAP reference of a recording with KNOWN lines, else all).
std::vector<int> scoredLandmarks(const core::Recording& rec, const std::string& landmarks,
                                 bool map_reference,
                                 const std::map<int, Eigen::Vector2d>& candidates) {
  if (landmarks != "known" && landmarks != "unknown" && landmarks != "all" && landmarks != "auto")
    throw std::invalid_argument(
        "the landmark scoring set must be known, unknown, all or auto (found '" +
        landmarks.substr(0, 40) + "')");
  std::vector<int> ids;
  if (landmarks == "known" || (landmarks == "auto" && map_reference && !rec.known.empty())) {
    for (const auto& [id, k] : rec.known) ids.push_back(id);
    if (ids.empty())
      throw std::invalid_argument(
          "the landmark scoring set is the KNOWN landmarks, but the recording has none");
  } else if (landmarks == "unknown") {
    for (const auto& [id, p] : candidates)
      if (!rec.known.count(id)) ids.push_back(id);
    if (ids.empty())
      throw std::invalid_argument(
          "the landmark scoring set is the landmarks that are not KNOWN, but every landmark is "
          "KNOWN");
  }
  return ids;
}

std::string timeText(double t) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", t);
  return buf;
}

eval::Reference mapReference(const core::Recording& rec, const ReferenceRequest& request) {
  const io::MapReference ref = io::loadMapReference(request.map_path);
  if (ref.poses.size() < rec.steps.size() ||
      (!request.input_truncated && ref.poses.size() != rec.steps.size()))
    throw core::InputError(request.map_path, 0,
                           "expected " + std::to_string(rec.steps.size()) +
                               " POSE records (one per step of the input" +
                               (request.input_truncated ? std::string(", or more") : "") +
                               "), found " + std::to_string(ref.poses.size()));
  // The reference must be this recording's: its POSE times are the steps' times (ocslam-map
  // writes them with 17 digits). A reference of another recording, or of a shifted clock, is
  // refused instead of being scored against.
  for (std::size_t k = 0; k < rec.steps.size(); ++k) {
    const double t = rec.steps[k].t, tr = ref.poses[k].t;
    if (std::abs(tr - t) > 1e-9 * std::max(1.0, std::abs(t)))
      throw core::InputError(request.map_path, ref.poses[k].line,
                             "expected POSE t = " + timeText(t) + " (step " + std::to_string(k) +
                                 " of the input), found t = " + timeText(tr) +
                                 ": the reference belongs to another recording");
  }
  const std::vector<int> ids = scoredLandmarks(rec, request.landmarks, true, [&] {
    std::map<int, Eigen::Vector2d> m;
    for (const auto& [id, l] : ref.landmarks) m[id] = l.p;
    return m;
  }());
  std::vector<core::Pose2> poses;
  for (const io::ReferencePose& p : ref.poses) poses.push_back(p.x);
  if (poses.size() > rec.steps.size()) poses.resize(rec.steps.size());  // --max-poses
  std::map<int, Eigen::Vector2d> lms;
  for (const auto& [id, l] : ref.landmarks) lms[id] = l.p;
  return eval::trajectoryReference(rec, poses, lms, ids);
}

}  // namespace

std::optional<eval::Reference> selectReference(const io::Dataset& data,
                                               const ReferenceRequest& request) {
  const core::Recording& rec = data.recording;
  if (!request.map_path.empty()) return mapReference(rec, request);
  const bool dataset_gps = data.format == io::DatasetFormat::kVictoriaRaw && !data.gps.empty();
  if (!request.gps_path.empty() || dataset_gps) {
    const bool own = request.gps_path.empty() || request.gps_path == "dataset";
    const auto fixes = own ? data.gps : io::loadPositionFixes(request.gps_path);
    if (fixes.empty())
      throw std::invalid_argument("the reference is the dataset's own GPS, but it has none");
    return eval::gpsReference(rec, fixes, request.gps_max_dt, request.gps_max_gap);
  }
  if (rec.hasTruth()) {
    eval::Reference truth = eval::truthReference(rec);
    truth.scored_landmarks = scoredLandmarks(rec, request.landmarks, false, rec.truth_landmarks);
    return truth;
  }
  return std::nullopt;
}

}  // namespace ocslam::replay
