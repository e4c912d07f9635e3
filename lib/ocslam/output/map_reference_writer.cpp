#include "ocslam/output/map_reference_writer.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "ocslam/core/angles.h"
#include "ocslam/io/atomic_file.h"

namespace ocslam::output {
namespace {

/// %.17g: 17 significant digits always read back to the same double.
void put(std::string& out, double v) {
  if (!std::isfinite(v))
    throw std::invalid_argument("MAP reference: cannot write a non-finite number");
  char buf[32];
  std::snprintf(buf, sizeof buf, " %.17g", v);
  out += buf;
}

std::string summaryComment(const batch::MapResult& r) {
  const batch::MapSummary& s = r.summary;
  std::ostringstream c;
  c.precision(10);
  c << "batch MAP of " << (r.source.empty() ? std::string("(unnamed recording)") : r.source) << "\n"
    << "solver " << s.solver << ", init " << s.init << ", gauge "
    << (s.first_pose_fixed ? "first pose constant" : "START prior") << "\n"
    << "iterations " << s.iterations << ", initial cost " << s.initial_cost << ", final cost "
    << s.final_cost << ", normalised chi2 " << s.normalizedChi2() << "\n"
    << "residuals " << s.residuals << ", free variables " << s.free_variables << ", converged "
    << (s.converged ? "yes" : "no");
  return c.str();
}

}  // namespace

io::MapReference toMapReference(const batch::MapResult& result) {
  io::MapReference ref;
  ref.poses.reserve(result.poses.size());
  for (std::size_t k = 0; k < result.poses.size(); ++k) {
    io::ReferencePose p;
    p.t = result.poses[k].t;
    p.x = result.poses[k].x;
    if (result.has_covariance && k < result.pose_covariances.size())
      p.cov = result.pose_covariances[k];
    ref.poses.push_back(p);
  }
  for (const auto& [id, p] : result.landmarks) {
    io::ReferenceLandmark l;
    l.p = p;
    const auto it = result.landmark_covariances.find(id);
    if (result.has_covariance && it != result.landmark_covariances.end()) l.cov = it->second;
    ref.landmarks[id] = l;
  }
  return ref;
}

std::string mapReferenceText(const io::MapReference& reference, const std::string& comment) {
  std::string out = std::string(io::kMapReferenceFormatLine) + "\n";
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) out += "# " + line + "\n";
  out += "# POSE t x y phi | POSE_COV t c_xx c_xy c_xphi c_yy c_yphi c_phiphi\n";
  for (std::size_t k = 0; k < reference.poses.size(); ++k) {
    const io::ReferencePose& p = reference.poses[k];
    if (k > 0 && p.t < reference.poses[k - 1].t)
      throw std::invalid_argument("MAP reference: pose times decrease");
    out += "POSE";
    put(out, p.t);
    put(out, p.x(0));
    put(out, p.x(1));
    put(out, core::wrapAngle(p.x(2)));
    out += "\n";
    if (p.cov) {
      const Eigen::Matrix3d& C = *p.cov;
      out += "POSE_COV";
      put(out, p.t);
      for (const double v : {C(0, 0), C(0, 1), C(0, 2), C(1, 1), C(1, 2), C(2, 2)}) put(out, v);
      out += "\n";
    }
  }
  out += "# LANDMARK id x y | LANDMARK_COV id c_xx c_xy c_yy\n";
  for (const auto& [id, l] : reference.landmarks) {
    if (id < 0) throw std::invalid_argument("MAP reference: negative landmark id");
    const std::string sid = " " + std::to_string(id);
    out += "LANDMARK" + sid;
    put(out, l.p(0));
    put(out, l.p(1));
    out += "\n";
    if (l.cov) {
      out += "LANDMARK_COV" + sid;
      for (const double v : {(*l.cov)(0, 0), (*l.cov)(0, 1), (*l.cov)(1, 1)}) put(out, v);
      out += "\n";
    }
  }
  return out;
}

void writeMapReference(const io::MapReference& reference, const std::string& path,
                       const std::string& comment) {
  const std::string text = mapReferenceText(reference, comment);  // all checks before the file
  io::AtomicFile file(path);
  file.stream() << text;
  file.commit();
}

void writeMapReference(const batch::MapResult& result, const std::string& path,
                       const std::string& extra_comment) {
  std::string comment = summaryComment(result);
  if (!extra_comment.empty()) comment += (comment.empty() ? "" : "\n") + extra_comment;
  writeMapReference(toMapReference(result), path, comment);
}

}  // namespace ocslam::output
