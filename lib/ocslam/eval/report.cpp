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
    return r.accuracy.scored ? cell(v, p) : std::string("-");
  };
  line("Robot position RMSE (m)", [&](const EstimatorReport& r) {
    return scored(r, r.accuracy.errors.robot_position_rmse_m, 4);
  });
  line("Robot heading RMSE (rad)", [&](const EstimatorReport& r) {
    const ErrorSummary& e = r.accuracy.errors;
    return e.has_heading ? scored(r, e.robot_heading_rmse_rad, 4) : "-";
  });
  line("Robot pose NEES", [&](const EstimatorReport& r) {
    const ErrorSummary& e = r.accuracy.errors;
    return e.has_heading ? scored(r, e.robot_pose_nees, 4) : "-";
  });
  line("Landmark position RMSE (m)", [&](const EstimatorReport& r) {
    const ErrorSummary& e = r.accuracy.errors;
    return r.accuracy.scored && e.has_landmarks ? cell(e.landmark_position_rmse_m, 4) : "-";
  });
  line("Landmark position NEES", [&](const EstimatorReport& r) {
    const ErrorSummary& e = r.accuracy.errors;
    return r.accuracy.scored && e.has_landmarks ? cell(e.landmark_position_nees, 4) : "-";
  });
  line("Landmarks mapped", [](const EstimatorReport& r) {
    return r.run ? std::to_string(r.run->landmarks_mapped) : std::string("-");
  });
  line("Outliers rejected",
       [](const EstimatorReport& r) { return std::to_string(r.work.outliers_rejected); });
  bool any_association = false;
  for (const EstimatorReport& r : rows) any_association |= r.association.has_value();
  if (any_association) {
    line("Sightings matched", [](const EstimatorReport& r) {
      return r.association ? std::to_string(r.association->matched) : std::string("-");
    });
    line("Sightings ambiguous", [](const EstimatorReport& r) {
      return r.association ? std::to_string(r.association->ambiguous_dropped) : std::string("-");
    });
    line("Candidates dropped (clutter)", [](const EstimatorReport& r) {
      return r.association ? std::to_string(r.association->clutter_dropped) : std::string("-");
    });
  }
  bool any_band = false;
  for (const EstimatorReport& r : rows)
    any_band |= r.accuracy.pose_nees_in_band_fraction.has_value();
  if (any_band)
    line("Steps with NEES in 95% band", [](const EstimatorReport& r) {
      if (!r.accuracy.pose_nees_in_band_fraction) return std::string("-");
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.0f%%", 100.0 * *r.accuracy.pose_nees_in_band_fraction);
      return std::string(buf);
    });
  bool any_statistics = false;
  for (const EstimatorReport& r : rows) any_statistics |= r.monte_carlo.has_value();
  if (any_statistics) {  // a Monte-Carlo study: the distribution and the verdict beside the mean
    line("Robot pose NEES, median", [&](const EstimatorReport& r) {
      return r.monte_carlo ? scored(r, r.monte_carlo->median_pose_nees, 4) : "-";
    });
    line("Diverged runs (in the mean)", [](const EstimatorReport& r) {
      return r.monte_carlo ? std::to_string(r.monte_carlo->diverged_runs) : std::string("-");
    });
    line("Pose ANEES in 95% interval", [&](const EstimatorReport& r) {
      if (!r.monte_carlo || !r.accuracy.scored) return std::string("-");
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.0f%% %s", 100.0 * r.monte_carlo->anees_inside_fraction,
                    r.monte_carlo->consistent ? "ok" : "no");
      return std::string(buf);
    });
  }
  const auto failed_runs = [](const EstimatorReport& r) {
    return r.monte_carlo ? r.monte_carlo->failed_runs : 0;
  };
  bool any_failure = false;
  for (const EstimatorReport& r : rows)
    any_failure |= (r.run && r.run->failed()) || failed_runs(r) > 0;
  if (any_failure)
    line("Numerical failure", [&](const EstimatorReport& r) {
      if (failed_runs(r) > 0) return std::to_string(failed_runs(r)) + " runs";
      return r.run && r.run->failed() ? "step " + std::to_string(r.run->failure_step)
                                      : std::string("-");
    });
  line("Total CPU time (s)", [](const EstimatorReport& r) { return cell(r.work.cpu_time_s, 4); });
  rule();
  return out.str();
}

}  // namespace ocslam::eval
