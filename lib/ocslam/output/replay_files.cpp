#include "ocslam/output/replay_files.h"

#include <algorithm>
#include <cstdio>

#include "ocslam/io/atomic_file.h"
#include "ocslam/output/json_keys.h"
#include "ocslam/output/trajectory_files.h"
#include "ocslam/output/version.h"

namespace ocslam::output {

using replay::EstimatorRun;
using replay::StepEstimate;

std::vector<std::pair<std::string, double>> workCounters(const eval::WorkReport& w) {
  std::vector<std::pair<std::string, double>> c = w.counters;
  if (w.cpu_split) {
    c.emplace_back(keys::kAssociationCpu, w.cpu_split->association_s);
    c.emplace_back(keys::kIncrementalCpu, w.cpu_split->incremental_s);
  }
  return c;
}

nlohmann::json estimatorJson(const eval::EstimatorReport& r) {
  nlohmann::json j;
  j[keys::kName] = r.name;
  auto num = [&](bool ok, double v) { return ok ? nlohmann::json(v) : nlohmann::json(nullptr); };
  const eval::Accuracy& a = r.accuracy;
  const eval::ErrorSummary& e = a.errors;
  const bool lm = a.scored && e.has_landmarks;
  j[keys::kPositionRmse] = num(a.scored, e.robot_position_rmse_m);
  const bool pose = a.scored && e.has_heading;
  j[keys::kHeadingRmse] = num(pose, e.robot_heading_rmse_rad);
  j[keys::kPoseNees] = num(pose, e.robot_pose_nees);
  j[keys::kPositionSigma] = num(a.scored, e.robot_position_sigma_m);
  j[keys::kHeadingSigma] = num(pose, e.robot_heading_sigma_rad);
  if (a.pose_nees_in_band_fraction) j[keys::kPoseNeesInBand] = *a.pose_nees_in_band_fraction;
  j[keys::kScoredPoses] = a.scored ? nlohmann::json(e.scored_steps) : nlohmann::json(nullptr);
  j[keys::kLandmarkRmse] = num(lm, e.landmark_position_rmse_m);
  j[keys::kLandmarkNees] = num(lm, e.landmark_position_nees);
  j[keys::kCpuTime] = r.work.cpu_time_s;
  j[keys::kOutliersRejected] = r.work.outliers_rejected;
  j[keys::kCholeskyJitters] = r.work.cholesky_jitters;
  if (r.association)
    j[keys::kAssociation] = {{keys::kAssociationMatched, r.association->matched},
                             {keys::kAssociationAmbiguous, r.association->ambiguous_dropped},
                             {keys::kAssociationClutter, r.association->clutter_dropped}};
  const std::vector<std::pair<std::string, double>> counters = workCounters(r.work);
  if (!counters.empty()) {
    nlohmann::json c = nlohmann::json::object();
    for (const auto& [key, value] : counters) c[key] = value;
    j[keys::kWorkCounters] = c;
  }
  if (r.run) {  // a single run's outcome (a Monte-Carlo row has its failed runs instead)
    const eval::RunOutcome& o = *r.run;
    j[keys::kFinalPose] = {o.final_pose(0), o.final_pose(1), o.final_pose(2)};
    j[keys::kFailure] = o.failed() ? nlohmann::json{{keys::kFailureStep, o.failure_step},
                                                    {keys::kFailureReason, o.failure_reason}}
                                   : nlohmann::json(nullptr);
    j[keys::kLandmarksMapped] = o.landmarks_mapped;
  }
  const eval::AlignmentReport& al = r.alignment;
  j[keys::kAlignment] = {{keys::kAlignmentMode, eval::alignmentModeName(al.mode)}};
  if (al.mode != eval::AlignmentMode::kNone)
    j[keys::kAlignment].update({{keys::kAlignmentTheta, al.T_ref_est.theta()},
                                {keys::kAlignmentTranslation,
                                 {al.T_ref_est.translation()(0), al.T_ref_est.translation()(1)}}});
  return j;
}

nlohmann::json replayJson(const std::string& input, const std::string& format_name,
                          const core::Recording& recording, const eval::Reference* reference,
                          const std::vector<EstimatorRun>& runs) {
  nlohmann::json j;
  j[keys::kVersion] = version();
  j[keys::kInput] = input;
  j[keys::kFormat] = format_name;
  j[keys::kReference] = reference ? nlohmann::json(reference->kind) : nlohmann::json(nullptr);
  j[keys::kPoses] = recording.steps.size();
  j[keys::kLandmarks] = recording.landmarkCount();
  j[keys::kMeasurements] = recording.measurementCount();
  j[keys::kFilters] = nlohmann::json::array();
  for (const auto& run : runs) j[keys::kFilters].push_back(estimatorJson(run.report));
  return j;
}

void writeJson(const std::string& path, const nlohmann::json& j) {
  io::writeFileAtomically(path, j.dump(2) + "\n");
}

void writeTrajectoryCsv(const std::string& path, const EstimatorRun& run,
                        const eval::Reference* reference) {
  io::AtomicFile f(path);
  std::ostream& out = f.stream();
  const bool scored = reference && !run.errors.position_sq.empty();
  out << "step,t,x,y,phi,P_xx,P_xy,P_xphi,P_yy,P_yphi,P_phiphi";
  if (scored) out << ",ref_x,ref_y,ref_phi,position_sq_error,heading_sq_error,pose_nees";
  out << "\n";
  char buf[512];
  for (std::size_t k = 0; k < run.result.trajectory.size(); ++k) {
    const StepEstimate& s = run.result.trajectory[k];
    std::snprintf(buf, sizeof buf,
                  "%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", k, s.t, s.x(0),
                  s.x(1), s.x(2), s.P(0, 0), s.P(0, 1), s.P(0, 2), s.P(1, 1), s.P(1, 2), s.P(2, 2));
    out << buf;
    if (scored && reference->validAt(k)) {
      const core::Pose2& xt = reference->poses[k];
      std::snprintf(buf, sizeof buf, ",%.17g,%.17g,%.17g", xt(0), xt(1), xt(2));
      out << buf;
      // A run that failed its health check is scored up to the failure only: its later steps
      // have no errors (empty cells).
      if (k < run.errors.position_sq.size()) {
        std::snprintf(buf, sizeof buf, ",%.17g,%.17g,%.17g", run.errors.position_sq[k],
                      run.errors.heading_sq[k], run.errors.pose_nees[k]);
        out << buf;
      } else {
        out << ",,,";
      }
    } else if (scored) {
      out << ",,,,,,";
    }
    out << "\n";
  }
  f.commit();
}

void writeLandmarksCsv(const std::string& path, const EstimatorRun& run) {
  io::AtomicFile f(path);
  f.stream() << "id,x,y,P_xx,P_xy,P_yy\n";
  char buf[256];
  for (const auto& [id, m] : run.result.final_map) {
    std::snprintf(buf, sizeof buf, "%d,%.17g,%.17g,%.17g,%.17g,%.17g\n", id, m.p(0), m.p(1),
                  m.P(0, 0), m.P(0, 1), m.P(1, 1));
    f.stream() << buf;
  }
  f.commit();
}

void writeReferenceLandmarksCsv(const std::string& path, const eval::Reference& reference) {
  io::AtomicFile f(path);
  f.stream() << "id,x,y,scored\n";
  char buf[256];
  for (const auto& [id, p] : reference.landmarks) {
    const bool scored =
        reference.scored_landmarks.empty() ||
        std::find(reference.scored_landmarks.begin(), reference.scored_landmarks.end(), id) !=
            reference.scored_landmarks.end();
    std::snprintf(buf, sizeof buf, "%d,%.17g,%.17g,%d\n", id, p(0), p(1), scored ? 1 : 0);
    f.stream() << buf;
  }
  f.commit();
}

void writeTrajectoryTum(const std::string& dir, const EstimatorRun& run) {
  std::vector<StepEstimate> poses;
  poses.reserve(run.result.trajectory.size());
  for (const StepEstimate& s : run.result.trajectory) poses.push_back({s.t, s.x, s.P});
  writeTum(dir + "/" + run.report.name + ".tum", poses);
  writePose2d(dir + "/" + run.report.name + ".pose2d", poses);
}

void writeReplayCsvs(const std::string& dir, const std::vector<EstimatorRun>& runs,
                     const eval::Reference* reference) {
  for (const auto& run : runs) {
    writeTrajectoryCsv(dir + "/" + run.report.name + ".csv", run, reference);
    writeLandmarksCsv(dir + "/" + run.report.name + "_landmarks.csv", run);
  }
  if (reference && !reference->landmarks.empty())
    writeReferenceLandmarksCsv(dir + "/reference_landmarks.csv", *reference);
}

bool writeReferenceTum(const std::string& dir, const core::Recording& recording,
                       const eval::Reference& reference) {
  if (!reference.has_heading) return false;
  std::vector<StepEstimate> poses;
  for (std::size_t k = 0; k < reference.poses.size() && k < recording.steps.size(); ++k)
    if (reference.validAt(k))
      poses.push_back({recording.steps[k].t, reference.poses[k], Eigen::Matrix3d::Zero()});
  writeTum(dir + "/reference.tum", poses);
  writePose2d(dir + "/reference.pose2d", poses);
  return true;
}

}  // namespace ocslam::output
