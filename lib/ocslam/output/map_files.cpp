#include "ocslam/output/map_files.h"

#include <cmath>
#include <cstdio>

#include "ocslam/output/json_keys.h"
#include "ocslam/output/version.h"

namespace ocslam::output {

nlohmann::json referenceTruthErrorJson(const eval::ReferenceTruthError& e) {
  return {{keys::kPoses, e.poses},
          {keys::kLandmarks, e.landmarks},
          {keys::kTruthPositionRmse, e.position_rmse_m},
          {keys::kTruthHeadingRmse, e.heading_rmse_rad},
          {keys::kTruthLandmarkRmse,
           e.landmarks ? nlohmann::json(e.landmark_rmse_m) : nlohmann::json()},
          {keys::kTruthSe2Alignment,
           {{keys::kAlignmentTheta, e.T_truth_ref.theta()},
            {keys::kAlignmentTranslation,
             {e.T_truth_ref.translation()(0), e.T_truth_ref.translation()(1)}}}},
          {keys::kTruthAlignedPositionRmse, e.aligned_position_rmse_m},
          {keys::kTruthAlignedHeadingRmse, e.aligned_heading_rmse_rad},
          {keys::kTruthAlignedLandmarkRmse,
           e.landmarks ? nlohmann::json(e.aligned_landmark_rmse_m) : nlohmann::json()}};
}

nlohmann::json mapJson(const std::string& input, const std::string& format_name,
                       const batch::MapResult& result,
                       const std::optional<eval::ReferenceTruthError>& truth_error) {
  const batch::MapSummary& s = result.summary;
  const double chi2 = s.normalizedChi2();
  return {{keys::kVersion, version()},
          {keys::kInput, input},
          {keys::kFormat, format_name},
          {keys::kPoses, result.poses.size()},
          {keys::kLandmarks, result.landmarks.size()},
          {keys::kMapSolver, s.solver},
          {keys::kMapInit, s.init},
          {keys::kMapIterations, s.iterations},
          {keys::kMapInitialCost, s.initial_cost},
          {keys::kMapFinalCost, s.final_cost},
          {keys::kMapNormalisedChi2, std::isfinite(chi2) ? nlohmann::json(chi2) : nlohmann::json()},
          {keys::kMapConverged, s.converged},
          {keys::kMapUsable, s.usable},
          {keys::kMapSolveTime, s.solver_time_s},
          {keys::kMapTruthError,
           truth_error ? referenceTruthErrorJson(*truth_error) : nlohmann::json(nullptr)}};
}

std::string referenceTruthErrorComment(const eval::ReferenceTruthError& e) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "error against the recording's truth (%d poses, %d landmarks):\n"
                "  position RMSE %.4f m, heading RMSE %.4f rad, landmark RMSE %.4f m\n"
                "  after an SE(2) alignment (%.4f rad, %.3f %.3f m): position %.4f m, heading "
                "%.4f rad, landmarks %.4f m",
                e.poses, e.landmarks, e.position_rmse_m, e.heading_rmse_rad, e.landmark_rmse_m,
                e.T_truth_ref.theta(), e.T_truth_ref.translation()(0),
                e.T_truth_ref.translation()(1), e.aligned_position_rmse_m,
                e.aligned_heading_rmse_rad, e.aligned_landmark_rmse_m);
  return buf;
}

}  // namespace ocslam::output
