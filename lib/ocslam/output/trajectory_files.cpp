#include "ocslam/output/trajectory_files.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "ocslam/core/angles.h"
#include "ocslam/core/input_error.h"
#include "ocslam/io/atomic_file.h"

namespace ocslam::output {

Eigen::Vector2d yawQuaternion(double phi) {
  const double h = 0.5 * core::wrapAngle(phi);
  return {std::sin(h), std::cos(h)};
}

double quaternionYaw(double qz, double qw) { return core::wrapAngle(2.0 * std::atan2(qz, qw)); }

void writeTum(const std::string& path, const std::vector<replay::StepEstimate>& poses) {
  io::AtomicFile f(path);
  f.stream() << "# t x y z qx qy qz qw\n";
  char buf[256];
  for (const replay::StepEstimate& p : poses) {
    const Eigen::Vector2d q = yawQuaternion(p.x(2));
    std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g 0 0 0 %.17g %.17g\n", p.t, p.x(0), p.x(1),
                  q(0), q(1));
    f.stream() << buf;
  }
  f.commit();
}

void writePose2d(const std::string& path, const std::vector<replay::StepEstimate>& poses) {
  io::AtomicFile f(path);
  f.stream() << "# t x y phi P_xx P_xy P_xphi P_yx P_yy P_yphi P_phix P_phiy P_phiphi\n";
  char buf[512];
  for (const replay::StepEstimate& p : poses) {
    int n = std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g %.17g", p.t, p.x(0), p.x(1), p.x(2));
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) n += std::snprintf(buf + n, sizeof buf - n, " %.17g", p.P(r, c));
    f.stream() << buf << "\n";
  }
  f.commit();
}

std::vector<replay::StepEstimate> readTum(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw core::InputError(path, 0, "expected a readable TUM trajectory");
  std::vector<replay::StepEstimate> out;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    double v[8];
    for (double& x : v)
      if (!(ss >> x)) throw core::InputError(path, n, "expected t x y z qx qy qz qw");
    replay::StepEstimate p;
    p.t = v[0];
    p.x = core::Pose2(v[1], v[2], quaternionYaw(v[6], v[7]));
    out.push_back(p);
  }
  return out;
}

}  // namespace ocslam::output
