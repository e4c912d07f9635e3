#include "ocslam/batch/covariance_recovery.h"

#include <stdexcept>

namespace ocslam::batch {

Eigen::MatrixXd recoverTrailingCovariance(const SqrtInformation& R, int first) {
  const int n = R.size();
  if (first < R.tailStart() || first > n)
    throw std::invalid_argument("recoverTrailingCovariance: columns outside the tail");
  const int m = n - first, off = first - R.tailStart();
  const auto T = R.tailBlock();
  const double* base = T.data();
  const Eigen::Index stride = T.outerStride();
  // Sigma is symmetric: row j holds column j, so both reads below are contiguous.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> S(m, m);
  for (int j = m - 1; j >= 0; --j) {
    for (int i = j; i >= 0; --i) {
      const double* r = base + (off + i) * stride + off;              // row i of R, local columns
      const double* s = S.data() + static_cast<Eigen::Index>(j) * m;  // Sigma_{k j}, k > i
      double acc = 0.0;
      for (int k = i + 1; k < m; ++k) acc += r[k] * s[k];
      const double rii = r[i];
      const double v = i == j ? (1.0 / rii - acc) / rii : -acc / rii;
      S(j, i) = v;
      S(i, j) = v;
    }
  }
  return S;
}

}  // namespace ocslam::batch
