#include "ocslam/output/map_files.h"

#include <cmath>
#include <cstdio>

#include "ocslam/output/version.h"

namespace ocslam::output {

nlohmann::json referenceTruthErrorJson(const eval::ReferenceTruthError& e) {
  return {
      {"poses", e.poses},
      {"landmarks", e.landmarks},
      {"position_rmse_m", e.position_rmse_m},
      {"heading_rmse_rad", e.heading_rmse_rad},
      {"landmark_rmse_m", e.landmarks ? nlohmann::json(e.landmark_rmse_m) : nlohmann::json()},
      {"se2_alignment",
       {{"theta_rad", e.alignment.theta}, {"translation_m", {e.alignment.t(0), e.alignment.t(1)}}}},
      {"aligned_position_rmse_m", e.aligned_position_rmse_m},
      {"aligned_heading_rmse_rad", e.aligned_heading_rmse_rad},
      {"aligned_landmark_rmse_m",
       e.landmarks ? nlohmann::json(e.aligned_landmark_rmse_m) : nlohmann::json()}};
}

nlohmann::json mapJson(const std::string& input, const std::string& format_name,
                       const batch::MapResult& result,
                       const std::optional<eval::ReferenceTruthError>& truth_error) {
  const batch::MapSummary& s = result.summary;
  const double chi2 = s.normalizedChi2();
  return {{"version", version()},
          {"input", input},
          {"format", format_name},
          {"poses", result.poses.size()},
          {"landmarks", result.landmarks.size()},
          {"solver", s.solver},
          {"init", s.init},
          {"iterations", s.iterations},
          {"initial_cost", s.initial_cost},
          {"final_cost", s.final_cost},
          {"normalised_chi2", std::isfinite(chi2) ? nlohmann::json(chi2) : nlohmann::json()},
          {"converged", s.converged},
          {"usable", s.usable},
          {"solve_time_s", s.solver_time_s},
          {"truth_error",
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
                e.alignment.theta, e.alignment.t(0), e.alignment.t(1), e.aligned_position_rmse_m,
                e.aligned_heading_rmse_rad, e.aligned_landmark_rmse_m);
  return buf;
}

}  // namespace ocslam::output
