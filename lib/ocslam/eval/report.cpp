#include "ocslam/eval/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace ocslam::eval {
namespace {

// Fixed point for ordinary values; %g beyond 1e5 so a diverged estimator's figures stay
// readable in their column instead of running over it.
std::string cell(double v, int precision) {
  char buf[64];
  if (std::isfinite(v) && std::abs(v) < 1e5)
    std::snprintf(buf, sizeof buf, "%.*f", precision, v);
  else
    std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

}  // namespace

std::string formatTable(const std::string& title, const std::vector<EstimatorReport>& rows) {
  constexpr int kLabel = 30;
  // Columns of 12, wider for a longer name, so that names never run together.
  int kCol = 12;
  for (const EstimatorReport& r : rows) kCol = std::max(kCol, static_cast<int>(r.name.size()) + 2);
  kCol = std::min(kCol, 64);
  std::ostringstream out;
  out << title << "\n";
  auto rule = [&] { out << std::string(kLabel + kCol * rows.size(), '-') << "\n"; };
  auto line = [&](const std::string& label, auto value_of) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%-*s", kLabel, label.c_str());
    out << buf;
    for (const EstimatorReport& r : rows) {
      std::snprintf(buf, sizeof buf, "%*s", kCol, value_of(r).substr(0, 62).c_str());
      out << buf;
    }
    out << "\n";
  };
  rule();
  line("", [](const EstimatorReport& r) { return r.name; });
  rule();
  const auto scored = [](const EstimatorReport& r, double v, int p) {
    return r.scored ? cell(v, p) : std::string("-");
  };
  line("Robot position RMSE (m)",
       [&](const EstimatorReport& r) { return scored(r, r.errors.robot_position_rmse_m, 4); });
  line("Robot heading RMSE (rad)", [&](const EstimatorReport& r) {
    return r.errors.has_heading ? scored(r, r.errors.robot_heading_rmse_rad, 4) : "-";
  });
  line("Robot pose NEES", [&](const EstimatorReport& r) {
    return r.errors.has_heading ? scored(r, r.errors.robot_pose_nees, 4) : "-";
  });
  line("Landmark position RMSE (m)", [&](const EstimatorReport& r) {
    return r.scored && r.errors.has_landmarks ? cell(r.errors.landmark_position_rmse_m, 4) : "-";
  });
  line("Landmark position NEES", [&](const EstimatorReport& r) {
    return r.scored && r.errors.has_landmarks ? cell(r.errors.landmark_position_nees, 4) : "-";
  });
  line("Landmarks mapped", [](const EstimatorReport& r) {
    return r.landmarks_mapped >= 0 ? std::to_string(r.landmarks_mapped) : std::string("-");
  });
  line("Outliers rejected",
       [](const EstimatorReport& r) { return std::to_string(r.outliers_rejected); });
  bool any_association = false;
  for (const EstimatorReport& r : rows) any_association |= r.associated;
  if (any_association) {
    line("Sightings matched", [](const EstimatorReport& r) {
      return r.associated ? std::to_string(r.associated_matched) : std::string("-");
    });
    line("Sightings ambiguous", [](const EstimatorReport& r) {
      return r.associated ? std::to_string(r.associated_ambiguous) : std::string("-");
    });
    line("Candidates dropped (clutter)", [](const EstimatorReport& r) {
      return r.associated ? std::to_string(r.associated_clutter) : std::string("-");
    });
  }
  bool any_band = false;
  for (const EstimatorReport& r : rows) any_band |= r.pose_nees_in_band_fraction >= 0;
  if (any_band)
    line("Steps with NEES in 95% band", [](const EstimatorReport& r) {
      if (r.pose_nees_in_band_fraction < 0) return std::string("-");
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.0f%%", 100.0 * r.pose_nees_in_band_fraction);
      return std::string(buf);
    });
  bool any_statistics = false;
  for (const EstimatorReport& r : rows) any_statistics |= r.has_run_statistics;
  if (any_statistics) {  // a Monte-Carlo study: the distribution and the verdict beside the mean
    line("Robot pose NEES, median", [&](const EstimatorReport& r) {
      return r.has_run_statistics ? scored(r, r.median_pose_nees, 4) : "-";
    });
    line("Diverged runs (in the mean)", [](const EstimatorReport& r) {
      return r.has_run_statistics ? std::to_string(r.diverged_runs) : std::string("-");
    });
    line("Pose ANEES in 95% interval", [&](const EstimatorReport& r) {
      if (!r.has_run_statistics || !r.scored) return std::string("-");
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.0f%% %s", 100.0 * r.anees_inside_fraction,
                    r.consistent ? "ok" : "no");
      return std::string(buf);
    });
  }
  bool any_failure = false;
  for (const EstimatorReport& r : rows) any_failure |= r.failure_step >= 0 || r.failed_runs > 0;
  if (any_failure)
    line("Numerical failure", [](const EstimatorReport& r) {
      if (r.failed_runs > 0) return std::to_string(r.failed_runs) + " runs";
      return r.failure_step >= 0 ? "step " + std::to_string(r.failure_step) : std::string("-");
    });
  line("Total CPU time (s)", [](const EstimatorReport& r) { return cell(r.cpu_time_s, 4); });
  rule();
  return out.str();
}

}  // namespace ocslam::eval
