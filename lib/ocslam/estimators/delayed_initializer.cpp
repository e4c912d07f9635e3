#include "ocslam/estimators/delayed_initializer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ocslam/core/angles.h"
#include "ocslam/estimators/covariance_propagation.h"

namespace ocslam::estimators {

Triangulation triangulate(double z_a, double var_a, const core::Pose2& T, const Eigen::Matrix3d& S,
                          double z_c, double var_c) {
  Triangulation out;
  const double beta = core::wrapAngle(T(2) + z_c - z_a);
  out.parallax = beta;
  const double D = std::sin(beta), cb = std::cos(beta);
  if (D == 0.0) return out;
  const double ca = std::cos(z_a), sa = std::sin(z_a);
  const double gc = T(2) + z_c, cc = std::cos(gc), sc = std::sin(gc);
  const double tx = T(0), ty = T(1);
  // s u_a = t + rho u_c: rho = (t x u_a) / sin(beta), s = (t x u_c) / sin(beta)
  const double N = tx * sa - ty * ca;
  out.rho = N / D;
  out.anchor_depth = (tx * sc - ty * cc) / D;
  if (!(out.rho > 0.0) || !(out.anchor_depth > 0.0) || !std::isfinite(out.rho)) return out;
  // J = d(rho, z_c) / d(t_x, t_y, psi, z_a, z_c)
  Eigen::Matrix<double, 2, 5> J = Eigen::Matrix<double, 2, 5>::Zero();
  const double d_beta = -N * cb / (D * D);  // d rho / d beta at fixed t, z_a
  J(0, 0) = sa / D;
  J(0, 1) = -ca / D;
  J(0, 2) = d_beta;
  J(0, 3) = (tx * ca + ty * sa) / D - d_beta;
  J(0, 4) = d_beta;
  J(1, 4) = 1.0;
  Eigen::Matrix<double, 5, 5> C = Eigen::Matrix<double, 5, 5>::Zero();
  C.topLeftCorner<3, 3>() = S;
  C(3, 3) = var_a;
  C(4, 4) = var_c;
  const Eigen::Matrix2d R = J * C * J.transpose();
  out.R = 0.5 * (R + R.transpose());
  out.valid = true;
  return out;
}

void DelayedInitializer::reset(int reserve) {
  anchors_.clear();
  anchors_.reserve(static_cast<std::size_t>(std::max(reserve, 8)));
}

void DelayedInitializer::propagate(const core::MotionModel& motion, const ControlVec& o,
                                   const ControlCov& Q, double dt) {
  // An anchor older than the window is dropped (its landmark's next bearing anchors anew).
  anchors_.erase(std::remove_if(anchors_.begin(), anchors_.end(),
                                [&](const Anchor& a) { return a.age >= options_.max_window; }),
                 anchors_.end());
  for (Anchor& a : anchors_) {
    // Dead reckoning in the anchor frame: T <- f(T, o) (10), S <- Phi S Phi^T + G Q G^T (33).
    const core::Pose2 next = motion.propagate(a.T, o, dt);
    const Eigen::Matrix3d Phi = core::MotionModel::robotJacobian(a.T.head<2>(), next.head<2>());
    const ControlJac G = motion.noiseJacobian(a.T(2), o, dt);
    const Eigen::Matrix3d S = propagateRobotCovariance(Phi, a.S, G, Q);
    a.S = 0.5 * (S + S.transpose());
    a.T = next;
    ++a.age;
  }
}

bool DelayedInitializer::offer(const core::Observation& obs, core::Observation* synthetic) {
  if (obs.z.size() != 1 || obs.R.rows() != 1)
    throw std::invalid_argument("delayed initialisation expects 1-D bearing measurements");
  const auto it = std::find_if(anchors_.begin(), anchors_.end(),
                               [&](const Anchor& a) { return a.id == obs.landmark_id; });
  if (it == anchors_.end()) {
    Anchor a;
    a.id = obs.landmark_id;
    a.z = obs.z(0);
    a.var = obs.R(0, 0);
    anchors_.push_back(a);
    return false;
  }
  if (it->age == 0) return false;  // a second bearing from the anchor pose adds no baseline
  const Triangulation tri = triangulate(it->z, it->var, it->T, it->S, obs.z(0), obs.R(0, 0));
  if (!tri.valid || std::abs(tri.parallax) < options_.min_parallax ||
      !(std::sqrt(tri.R(0, 0)) <= options_.max_relative_range_sigma * tri.rho))
    return false;
  synthetic->landmark_id = obs.landmark_id;
  synthetic->line = obs.line;
  synthetic->z.resize(2);
  synthetic->z << tri.rho, obs.z(0);
  synthetic->R = tri.R;
  anchors_.erase(it);
  return true;
}

}  // namespace ocslam::estimators
