#pragma once
// Angle helpers. Every heading and every bearing innovation in ocslam goes through wrapAngle.

#include <cmath>
#include <type_traits>

namespace ocslam::core {

constexpr double kPi = 3.14159265358979323846;

/// Wraps an angle to (-pi, pi]. Templated so that Ceres jets can use it too.
template <typename T>
inline T wrapAngle(const T& a) {
  using std::atan2;
  using std::cos;
  using std::sin;
  if constexpr (std::is_floating_point_v<T>) {
    if (a > -kPi && a <= kPi) return a;  // the common case costs one compare
    T r = std::fmod(a + kPi, 2.0 * kPi);
    if (r <= 0) r += 2.0 * kPi;
    return r - kPi;
  } else {
    return atan2(sin(a), cos(a));
  }
}

/// The representative of `a` closest to `ref` (used to unwrap sigma-point angles around the
/// central point before means and covariances are formed).
inline double unwrapNear(double a, double ref) { return ref + wrapAngle(a - ref); }

}  // namespace ocslam::core
