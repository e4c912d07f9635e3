#include "ocslam/estimators/slam_state.h"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <utility>

// The covariance kernels below are plain loops that the compiler vectorises. On x86-64 Linux with
// GCC they are also built for AVX2 and AVX-512 and the best one is picked at load time (ifunc);
// floating-point contraction is off in them, so every clone computes each entry with the same
// multiplications and additions as the baseline SSE2 build: the result is bit-identical on every
// machine, and (i, j) equals (j, i) exactly.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define OCSLAM_COV_KERNEL \
  __attribute__((target_clones("avx512f", "avx2", "default"), optimize("fp-contract=off")))
#else
#define OCSLAM_COV_KERNEL
#endif

namespace ocslam::estimators {
namespace {

/// Square tiles for the transposing copies: two 32 x 32 tiles of doubles stay in L1.
constexpr int kTile = 32;

OCSLAM_COV_KERNEL void downdateRank1(double* __restrict C, Eigen::Index ldc, int n,
                                     const double* __restrict w0) {
  for (int j = 0; j < n; ++j) {
    double* __restrict c = C + j * ldc;
    const double a = w0[j];
    for (int i = 0; i < n; ++i) c[i] -= w0[i] * a;
  }
}

OCSLAM_COV_KERNEL void downdateRank2(double* __restrict C, Eigen::Index ldc, int n,
                                     const double* __restrict w0, const double* __restrict w1) {
  for (int j = 0; j < n; ++j) {
    double* __restrict c = C + j * ldc;
    const double a = w0[j], b = w1[j];
    for (int i = 0; i < n; ++i) c[i] -= w0[i] * a + w1[i] * b;
  }
}

}  // namespace

void symmetricDowndate(double* C, Eigen::Index ldc, int n, const double* W, Eigen::Index ldw,
                       int m) {
  // Rank 2 (a 2-D measurement) and rank 1 in one pass; higher ranks in passes of two.
  int k = 0;
  for (; k + 1 < m; k += 2) downdateRank2(C, ldc, n, W + k * ldw, W + (k + 1) * ldw);
  if (k < m) downdateRank1(C, ldc, n, W + k * ldw);
}

SlamState::SlamState(const core::Pose2& x0, const Eigen::Matrix3d& P0, int reserve_landmarks) {
  const int landmarks = std::max(reserve_landmarks, 8);
  reserve(3 + 2 * landmarks);
  slot_.reserve(landmarks);
  ids_.reserve(landmarks);
  n_ = 3;
  x_.head<3>() = x0;
  x_(2) = core::wrapAngle(x_(2));
  P_.block<3, 3>(off_, 0) = P0;
}

SlamState::SlamState(const SlamState& other) : slot_(other.slot_), ids_(other.ids_) {
  slot_.reserve(other.slot_.capacity());
  ids_.reserve(other.ids_.capacity());
  reserve(other.cap_);  // a buffer of its own, aligned afresh
  n_ = other.n_;
  x_.head(n_) = other.x_.head(n_);
  cov() = other.cov();
}

SlamState& SlamState::operator=(const SlamState& other) {
  if (this != &other) {
    SlamState copy(other);
    *this = std::move(copy);
  }
  return *this;
}

SlamState::SlamState(SlamState&& other) noexcept { *this = std::move(other); }

SlamState& SlamState::operator=(SlamState&& other) noexcept {
  if (this != &other) {
    x_.swap(other.x_);
    P_.swap(other.P_);
    std::swap(n_, other.n_);
    std::swap(cap_, other.cap_);
    std::swap(off_, other.off_);
    slot_.swap(other.slot_);
    ids_.swap(other.ids_);
  }
  return *this;
}

void SlamState::reserve(int n) {
  if (n <= cap_) return;
  const int cap = std::max(n, 2 * cap_);
  // Leading dimension: cap rounded up to 8 doubles, plus 8 rows of room for the offset that
  // aligns row 0 of every column to 64 bytes.
  const int ld = (cap + 7) / 8 * 8 + 8;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(cap);
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(ld, cap);
  const auto addr = reinterpret_cast<std::uintptr_t>(P.data());
  const int off = static_cast<int>(((64 - addr % 64) % 64) / sizeof(double));
  x.head(n_) = x_.head(n_);
  P.block(off, 0, n_, n_) = P_.block(off_, 0, n_, n_);
  x_.swap(x);
  P_.swap(P);
  off_ = off;
  cap_ = cap;
}

void SlamState::setRobot(const core::Pose2& x) {
  x_.head<3>() = x;
  x_(2) = core::wrapAngle(x(2));
}

int SlamState::addLandmark(int id, const Eigen::Vector2d& p,
                           const Eigen::Ref<const Eigen::MatrixXd>& P_Lx,
                           const Eigen::Matrix2d& P_LL) {
  if (slotOf(id) >= 0) throw std::logic_error("landmark already in the state");
  if (P_Lx.rows() != 2 || P_Lx.cols() != n_) throw std::logic_error("P_Lx must be 2 x n");
  reserve(n_ + 2);
  const int slot = landmarkCount();
  x_.segment<2>(n_) = p;
  P_.block(off_ + n_, 0, 2, n_) = P_Lx;  // (51) [A_x 0] P
  P_.block(off_, n_, n_, 2) = P_Lx.transpose();
  P_.block<2, 2>(off_ + n_, n_) = 0.5 * (P_LL + P_LL.transpose());
  n_ += 2;
  slot_.insert(std::lower_bound(slot_.begin(), slot_.end(), std::pair<int, int>(id, INT_MIN)),
               {id, slot});
  ids_.push_back(id);
  return slot;
}

int SlamState::addLandmarkFromRobot(int id, const Eigen::Vector2d& p,
                                    const Eigen::Matrix<double, 2, 3>& A_x,
                                    const Eigen::Matrix2d& P_LL) {
  if (slotOf(id) >= 0) throw std::logic_error("landmark already in the state");
  reserve(n_ + 2);
  const int slot = landmarkCount();
  const int n = n_;
  x_.segment<2>(n) = p;
  // (49)-(50) P_xL = P_xR A_x^T: the two new columns from the robot's three (contiguous), then
  // copied onto the two new rows. P is exactly symmetric, so this is A_x P_Rx too.
  const Eigen::Index ld = P_.outerStride();
  double* P = P_.data() + off_;
  const double* c0 = P;
  const double* c1 = P + ld;
  const double* c2 = P + 2 * ld;
  double* l0 = P + n * ld;
  double* l1 = P + (n + 1) * ld;
  const double a00 = A_x(0, 0), a01 = A_x(0, 1), a02 = A_x(0, 2);
  const double a10 = A_x(1, 0), a11 = A_x(1, 1), a12 = A_x(1, 2);
  for (int i = 0; i < n; ++i) {
    l0[i] = a00 * c0[i] + a01 * c1[i] + a02 * c2[i];
    l1[i] = a10 * c0[i] + a11 * c1[i] + a12 * c2[i];
  }
  for (int i = 0; i < n; ++i) {
    P[n + i * ld] = l0[i];
    P[n + 1 + i * ld] = l1[i];
  }
  P_.block<2, 2>(off_ + n, n) = 0.5 * (P_LL + P_LL.transpose());
  n_ += 2;
  slot_.insert(std::lower_bound(slot_.begin(), slot_.end(), std::pair<int, int>(id, INT_MIN)),
               {id, slot});
  ids_.push_back(id);
  return slot;
}

void SlamState::subtractOuterProduct(const Eigen::Ref<const Eigen::MatrixXd>& W) {
  if (W.rows() != n_) throw std::logic_error("W must have n rows");
  symmetricDowndate(P_.data() + off_, P_.outerStride(), n_, W.data(), W.outerStride(),
                    static_cast<int>(W.cols()));
}

void SlamState::mirrorLowerToUpper() {
  // Tile by tile, so the strided side of the transpose stays in cache.
  const Eigen::Index ld = P_.outerStride();
  double* P = P_.data() + off_;
  for (int jb = 0; jb < n_; jb += kTile) {
    const int je = std::min(jb + kTile, n_);
    for (int ib = jb; ib < n_; ib += kTile) {
      const int ie = std::min(ib + kTile, n_);
      for (int j = jb; j < je; ++j)
        for (int i = std::max(ib, j + 1); i < ie; ++i) P[j + i * ld] = P[i + j * ld];
    }
  }
}

void SlamState::symmetrize() {
  const Eigen::Index ld = P_.outerStride();
  double* P = P_.data() + off_;
  for (int jb = 0; jb < n_; jb += kTile) {
    const int je = std::min(jb + kTile, n_);
    for (int ib = jb; ib < n_; ib += kTile) {
      const int ie = std::min(ib + kTile, n_);
      for (int j = jb; j < je; ++j)
        for (int i = std::max(ib, j + 1); i < ie; ++i) {
          const double v = 0.5 * (P[i + j * ld] + P[j + i * ld]);
          P[i + j * ld] = v;
          P[j + i * ld] = v;
        }
    }
  }
}

}  // namespace ocslam::estimators
