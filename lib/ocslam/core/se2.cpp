#include "ocslam/core/se2.h"

#include <algorithm>
#include <cmath>

namespace ocslam::core {

Se2d fitSe2(const std::vector<Eigen::Vector2d>& points_in_b,
            const std::vector<Eigen::Vector2d>& points_in_a) {
  const std::size_t n = std::min(points_in_b.size(), points_in_a.size());
  if (n < 2) return Se2d();
  Eigen::Vector2d c_b = Eigen::Vector2d::Zero(), c_a = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    c_b += points_in_b[i];
    c_a += points_in_a[i];
  }
  c_b /= static_cast<double>(n);
  c_a /= static_cast<double>(n);
  // H = sum (p_B - c_B)(p_A - c_A)^T; the best angle is atan2(H01 - H10, H00 + H11).
  Eigen::Matrix2d H = Eigen::Matrix2d::Zero();
  for (std::size_t i = 0; i < n; ++i)
    H += (points_in_b[i] - c_b) * (points_in_a[i] - c_a).transpose();
  if (H.norm() == 0.0) return Se2d();
  const double theta = std::atan2(H(0, 1) - H(1, 0), H(0, 0) + H(1, 1));
  const Eigen::Vector2d rotated_c_b = rotation(theta) * c_b;
  return Se2d(theta, c_a - rotated_c_b);
}

}  // namespace ocslam::core
