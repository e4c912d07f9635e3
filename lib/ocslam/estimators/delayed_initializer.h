#pragma once
// DelayedInitializer: the one delayed landmark initialisation every estimator shares, for
// measurement models that cannot place a landmark from one measurement (bearing-only, the
// paper's Section VII-B; it cites Bailey's constrained initialisation [54]).
//
// Rule (docs/estimators.md, "Delayed initialisation"):
//   * The first bearing z_a of a landmark not in the state becomes its anchor. From then on the
//     pose of the robot relative to the anchor pose, T = (t, psi), is dead-reckoned from the
//     odometry alone, T_{k+1} = f(T_k, o_k), with its covariance
//     S_{k+1} = Phi S_k Phi^T + G Q G^T, S = 0 at the anchor (the conditional covariance of
//     the current pose given the anchor pose).
//   * A later bearing z_c is triangulated with the anchor ray in the anchor frame:
//     s u_a = t + rho u_c, u_a = [cos z_a, sin z_a], u_c = [cos(psi + z_c), sin(psi + z_c)],
//     rho = (t x u_a) / sin(beta), beta = psi + z_c - z_a (the parallax).
//   * It is accepted when both depths are positive, |beta| >= min_parallax and the first-order
//     range sigma satisfies sigma_rho <= max_relative_range_sigma * rho (the baseline /
//     parallax test: the inverse is close to linear over the range uncertainty).
//   * Then the landmark is initialised at the current pose by the synthetic range-bearing
//     measurement z' = [rho, z_c] with R' = J blkdiag(S, s_a^2, s_c^2) J^T, J = d(rho, z_c) /
//     d(t, psi, z_a, z_c): each estimator runs its own range-bearing initialisation (42)-(53)
//     on it, so the joint covariance P_Lx = A_x P_Rx and the OC nullspace entries are formed
//     exactly as for range-bearing SLAM.
//   * An anchor older than max_window steps is dropped; the next bearing starts a new one.
// The synthetic measurement is a function of the recorded data only (odometry and bearings),
// not of any estimate, so every estimator initialises from the same z' and R'.

#include <Eigen/Core>
#include <vector>

#include "ocslam/core/motion_model.h"
#include "ocslam/core/recording.h"

namespace ocslam::estimators {

struct DelayedInitOptions {
  double min_parallax = 0.0873;           ///< rad (5 deg): smallest accepted |beta|
  double max_relative_range_sigma = 0.2;  ///< accept when sigma_rho <= this * rho
  int max_window = 50;                    ///< steps an anchor is kept
};

/// A triangulation of two bearings (anchor frame): the range from the current pose, the
/// parallax and the 2 x 2 covariance of z' = [rho, z_c].
struct Triangulation {
  bool valid = false;  ///< both depths positive and sin(beta) != 0
  double rho = 0.0;    ///< range from the current pose
  double anchor_depth = 0.0;
  double parallax = 0.0;  ///< beta, wrapped to (-pi, pi]
  Eigen::Matrix2d R = Eigen::Matrix2d::Zero();
};

/// Triangulates the anchor bearing z_a (variance var_a, at the origin of the anchor frame)
/// with the bearing z_c (variance var_c) from the relative pose T (covariance S).
Triangulation triangulate(double z_a, double var_a, const core::Pose2& T, const Eigen::Matrix3d& S,
                          double z_c, double var_c);

class DelayedInitializer {
 public:
  explicit DelayedInitializer(DelayedInitOptions options = {}) : options_(options) {}
  void reset(int reserve = 0);
  /// Advances every anchor's relative pose by one propagation (o held for dt, covariance Q).
  void propagate(const core::MotionModel& motion, const ControlVec& o, const ControlCov& Q,
                 double dt);
  /// A 1-D bearing `obs` of a landmark not in the state. Returns true and the synthetic
  /// range-bearing observation when the landmark can be initialised (its anchor is then
  /// dropped); otherwise buffers it (as the anchor if it has none) and returns false.
  bool offer(const core::Observation& obs, core::Observation* synthetic);
  /// Landmarks waiting for parallax.
  int pending() const { return static_cast<int>(anchors_.size()); }
  const DelayedInitOptions& options() const { return options_; }

 private:
  struct Anchor {
    int id = -1;
    int age = 0;  ///< propagations since the anchor bearing
    double z = 0.0, var = 0.0;
    core::Pose2 T = core::Pose2::Zero();  ///< current pose in the anchor frame
    Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  };
  DelayedInitOptions options_;
  std::vector<Anchor> anchors_;
};

}  // namespace ocslam::estimators
