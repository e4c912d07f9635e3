#pragma once
// Rigid motions of the plane, SE(2), with their frames in their names (docs/conventions.md,
// "Frames"). Templated so that Ceres jets can use them (the batch factors); core does not
// include Ceres: a jet brings its own cos, sin and atan2, found by argument-dependent lookup.

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "ocslam/core/angles.h"
#include "ocslam/core/pose2.h"

namespace ocslam::core {

/// A rigid motion of the plane. `Se2<T> T_A_B` maps coordinates in frame B into frame A:
///   p_A = R(theta) p_B + t,
/// where theta is the angle from A's x axis to B's and t is B's origin in A (R(theta) is C(theta)
/// of core/pose2.h). Composition chains the frames, T_A_C = T_A_B * T_B_C, and
/// T_B_A = T_A_B.inverse(). A robot pose x = [x, y, phi] IS the transform T_G_R from the robot
/// frame to the global one (fromPose, toPose). T is double or a ceres::Jet.
template <typename T>
class Se2 {
 public:
  using Vector2 = Eigen::Matrix<T, 2, 1>;
  using Vector3 = Eigen::Matrix<T, 3, 1>;
  using Matrix2 = Eigen::Matrix<T, 2, 2>;

  /// The identity.
  Se2() : theta_(T(0.0)), t_(T(0.0), T(0.0)) {}
  /// Rotation angle theta (kept as given) and translation t.
  Se2(const T& theta, const Vector2& t) : theta_(theta), t_(t) {}

  /// The pose x = [x, y, phi] of frame B in frame A, as T_A_B: theta = phi, t = (x, y).
  static Se2 fromPose(const Vector3& x) { return Se2(x(2), Vector2(x(0), x(1))); }
  /// [t, theta]: the pose of frame B in frame A (theta as stored, not wrapped again).
  Vector3 toPose() const { return Vector3(t_(0), t_(1), theta_); }

  const T& theta() const { return theta_; }
  const Vector2& translation() const { return t_; }

  /// R(theta) = [[cos, -sin], [sin, cos]].
  Matrix2 rotation() const { return rotationOf(theta_); }

  /// T_A_C = T_A_B * T_B_C: angles add (wrapped to (-pi, pi] as every heading), t_A_C =
  /// T_A_B * t_B_C. So that (T_A_B * fromPose(x_B)).toPose() is T_A_B * x_B.
  Se2 operator*(const Se2& T_B_C) const {
    return Se2(wrapAngle(T_B_C.theta_ + theta_), transformPoint(T_B_C.t_));
  }

  /// T_B_A: theta -> -theta, t -> -R(-theta) t.
  Se2 inverse() const {
    const T minus_theta = -theta_;
    return Se2(minus_theta, -(rotationOf(minus_theta) * t_));
  }

  /// A point or a pose in frame B, in frame A. A 2-vector p_B gives R(theta) p_B + t; a pose
  /// [x, y, phi] (core::Pose2, or a 3-vector of T) gives its position so transformed and the
  /// heading wrap(phi + theta).
  template <typename Derived>
  auto operator*(const Eigen::MatrixBase<Derived>& v_B) const {
    static_assert(Derived::ColsAtCompileTime == 1 &&
                      (Derived::RowsAtCompileTime == 2 || Derived::RowsAtCompileTime == 3),
                  "Se2 transforms a 2-vector (a point) or a 3-vector (a pose)");
    if constexpr (Derived::RowsAtCompileTime == 2) {
      return transformPoint(Vector2(v_B));
    } else {
      const Vector2 p_A = transformPoint(Vector2(v_B(0), v_B(1)));
      return Vector3(p_A(0), p_A(1), wrapAngle(v_B(2) + theta_));
    }
  }

  /// T_A_B.inverse() * p_A without forming the inverse: R(theta)^T (p_A - t), each entry as
  /// (cos, sin) against the difference (the robot-frame vector r of docs/conventions.md).
  Vector2 inverseTimes(const Vector2& p_A) const {
    using std::cos;
    using std::sin;
    const Vector2 v(p_A(0) - t_(0), p_A(1) - t_(1));
    const T c = cos(theta_), s = sin(theta_);
    return Vector2(c * v(0) + s * v(1), -s * v(0) + c * v(1));
  }

 private:
  static Matrix2 rotationOf(const T& theta) {
    using std::cos;
    using std::sin;
    const T s = sin(theta), c = cos(theta);
    Matrix2 R;
    R << c, -s, s, c;
    return R;
  }

  Vector2 transformPoint(const Vector2& p_B) const {
    const Vector2 rotated = rotation() * p_B;
    return rotated + t_;
  }

  T theta_;
  Vector2 t_;
};

using Se2d = Se2<double>;

/// The T_A_B minimising sum_i |T_A_B p_B,i - p_A,i|^2 over the pairs (points_in_b[i],
/// points_in_a[i]) (the first min(sizes) of each), in closed form (2-D Procrustes without scale):
/// the centroids c_B, c_A; H = sum (p_B,i - c_B)(p_A,i - c_A)^T; theta = atan2(H01 - H10,
/// H00 + H11); t = c_A - R(theta) c_B. With fewer than two points, or all of them at their
/// centroid (H = 0), the identity.
Se2d fitSe2(const std::vector<Eigen::Vector2d>& points_in_b,
            const std::vector<Eigen::Vector2d>& points_in_a);

}  // namespace ocslam::core
