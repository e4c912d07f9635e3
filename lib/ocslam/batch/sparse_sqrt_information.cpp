#include "ocslam/batch/sparse_sqrt_information.h"

#include <cholmod.h>

#include <SuiteSparseQR.hpp>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ocslam::batch {

void SqrtInformation::clear() {
  n_ = 0;
  tail_start_ = 0;
  head_.resize(0, 0);
  d_.resize(0);
  tail_nnz_at_factorization_ = 0;
}

void SqrtInformation::reserveTail(int t) {
  if (T_.rows() >= t) return;
  const int cap = std::max<int>(t, std::max<int>(16, 3 * static_cast<int>(T_.rows()) / 2));
  RowMajorMatrix grown = RowMajorMatrix::Zero(cap, cap);
  const int used = tailSize();
  grown.topLeftCorner(used, used) = T_.topLeftCorner(used, used);
  T_.swap(grown);
}

bool SqrtInformation::factorize(const Eigen::SparseMatrix<double>& J, const Eigen::VectorXd& b,
                                int tail_start) {
  if (tail_start < 0 || tail_start > J.cols() || b.size() != J.rows())
    throw std::invalid_argument("SqrtInformation::factorize: inconsistent sizes");
  if (J.rows() < J.cols()) {
    clear();
    return false;
  }
  // Sparse QR of J itself (SuiteSparseQR, the caller's column order kept, no column dropped):
  // a Cholesky of J^T J would square the condition number, which the stiff lateral sigma of the
  // odometry factors (1e-6 m) makes ~1e20. The [C, R] = qr(J, b) form applies Q^T to b while
  // it factorises, so Q is never stored, and R comes back column-compressed.
  using Long = SuiteSparse_long;
  Eigen::SparseMatrix<double, Eigen::ColMajor, Long> A = J;
  A.makeCompressed();
  cholmod_sparse As{};
  As.nrow = static_cast<std::size_t>(A.rows());
  As.ncol = static_cast<std::size_t>(A.cols());
  As.nzmax = static_cast<std::size_t>(A.nonZeros());
  As.p = A.outerIndexPtr();
  As.i = A.innerIndexPtr();
  As.x = A.valuePtr();
  As.stype = 0;
  As.itype = CHOLMOD_LONG;
  As.xtype = CHOLMOD_REAL;
  As.dtype = CHOLMOD_DOUBLE;
  As.sorted = 1;
  As.packed = 1;
  Eigen::VectorXd rhs = b;
  cholmod_dense Bd{};
  Bd.nrow = Bd.d = Bd.nzmax = static_cast<std::size_t>(rhs.size());
  Bd.ncol = 1;
  Bd.x = rhs.data();
  Bd.xtype = CHOLMOD_REAL;
  Bd.dtype = CHOLMOD_DOUBLE;
  cholmod_common cc;
  cholmod_l_start(&cc);
  cholmod_dense* C = nullptr;
  cholmod_sparse* Rs = nullptr;
  Long* E = nullptr;
  // tol = -1: no column is ever treated as zero (rank is checked below instead).
  const Long rank = SuiteSparseQR<double>(SPQR_ORDERING_FIXED, -1.0, static_cast<Long>(A.cols()),
                                          &As, &Bd, &C, &Rs, &E, &cc);
  const int n = static_cast<int>(A.cols());
  bool ok = C != nullptr && Rs != nullptr && E == nullptr && rank >= n;
  if (ok) {
    startFactor(n, tail_start);
    d_ = Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(C->x), n_);  // d = Q^T b
    const Long* Rp = static_cast<const Long*>(Rs->p);
    const Long* Ri = static_cast<const Long*>(Rs->i);
    const double* Rx = static_cast<const double*>(Rs->x);
    // Head rows (row-major, from triplets: linear in the non-zeros) and the dense tail,
    // straight from R's columns.
    head_entries_.clear();
    int diagonals = 0;  // non-zero diagonal entries: all n of them for a full-rank R
    for (int j = 0; j < n_; ++j)
      for (Long k = Rp[j]; k < Rp[j + 1]; ++k) {
        const int i = static_cast<int>(Ri[k]);
        if (i == j && Rx[k] != 0.0) ++diagonals;
        if (i < tail_start_) {
          head_entries_.emplace_back(i, j, Rx[k]);
        } else {
          T_(i - tail_start_, j - tail_start_) = Rx[k];
          ++tail_nnz_at_factorization_;
        }
      }
    head_.resize(tail_start_, n_);
    head_.setFromTriplets(head_entries_.begin(), head_entries_.end());
    ok = diagonals == n_ && d_.allFinite();
  }
  cholmod_l_free_dense(&C, &cc);
  cholmod_l_free_sparse(&Rs, &cc);
  if (E != nullptr) cholmod_l_free(static_cast<std::size_t>(n), sizeof(Long), E, &cc);
  cholmod_l_finish(&cc);
  if (!ok) clear();
  return ok;
}

void SqrtInformation::startFactor(int n, int tail_start) {
  n_ = n;
  tail_start_ = tail_start;
  const int t = n_ - tail_start_;
  if (T_.rows() < t) T_.resize(std::max(16, 2 * t), std::max(16, 2 * t));
  T_.topLeftCorner(t, t).setZero();
  tail_nnz_at_factorization_ = 0;
}

bool SqrtInformation::factorizeNormal(const Eigen::SparseMatrix<double>& J,
                                      const Eigen::VectorXd& b, int tail_start) {
  if (tail_start < 0 || tail_start > J.cols() || b.size() != J.rows())
    throw std::invalid_argument("SqrtInformation::factorizeNormal: inconsistent sizes");
  using Long = SuiteSparse_long;
  const int n = static_cast<int>(J.cols());
  const Eigen::SparseMatrix<double> JtJ = J.transpose() * J;
  Eigen::SparseMatrix<double, Eigen::ColMajor, Long> A = JtJ.triangularView<Eigen::Upper>();
  A.makeCompressed();
  Eigen::VectorXd y = J.transpose() * b;
  cholmod_sparse As{};
  As.nrow = As.ncol = static_cast<std::size_t>(n);
  As.nzmax = static_cast<std::size_t>(A.nonZeros());
  As.p = A.outerIndexPtr();
  As.i = A.innerIndexPtr();
  As.x = A.valuePtr();
  As.stype = 1;  // the upper triangle holds the symmetric matrix
  As.itype = CHOLMOD_LONG;
  As.xtype = CHOLMOD_REAL;
  As.dtype = CHOLMOD_DOUBLE;
  As.sorted = 1;
  As.packed = 1;
  cholmod_common cc;
  cholmod_l_start(&cc);
  cc.nmethods = 1;  // the caller's order, and no postordering of the elimination tree
  cc.method[0].ordering = CHOLMOD_NATURAL;
  cc.postorder = 0;
  // Simplicial: R's supernodes here are small (the pose chain, a landmark tail of a few
  // hundred columns), where a BLAS call per supernode costs more than the arithmetic.
  cc.supernodal = CHOLMOD_SIMPLICIAL;
  cc.final_ll = 1;
  cholmod_factor* L = cholmod_l_analyze(&As, &cc);
  bool ok = L != nullptr && cholmod_l_factorize(&As, L, &cc) && cc.status == CHOLMOD_OK &&
            L->minor == static_cast<std::size_t>(n) &&
            cholmod_l_change_factor(CHOLMOD_REAL, 1, 0, 1, 1, L, &cc);
  if (ok) {
    const Long* perm = static_cast<const Long*>(L->Perm);
    for (int j = 0; ok && perm != nullptr && j < n; ++j) ok = perm[j] == j;
  }
  if (ok)
    ok = setFromCholesky(n, tail_start, static_cast<const Long*>(L->p),
                         static_cast<const Long*>(L->i), static_cast<const double*>(L->x), y);
  cholmod_l_free_factor(&L, &cc);
  cholmod_l_finish(&cc);
  if (!ok) clear();
  return ok;
}

bool SqrtInformation::setFromCholesky(int n, int tail_start, const long* Lp, const long* Li,
                                      const double* Lx, const Eigen::VectorXd& g) {
  if (tail_start < 0 || tail_start > n || g.size() != n)
    throw std::invalid_argument("SqrtInformation::setFromCholesky: inconsistent sizes");
  Eigen::VectorXd y = g;
  startFactor(n, tail_start);
  // Column j of L is row j of R: the head's rows are L's first columns as they stand
  // (compressed rows), the tail's are copied into the dense triangle.
  const long head_nnz = Lp[tail_start_] - Lp[0];
  head_.resize(tail_start_, n_);
  head_.resizeNonZeros(head_nnz);
  int* outer = head_.outerIndexPtr();
  int* inner = head_.innerIndexPtr();
  double* values = head_.valuePtr();
  bool ok = true;
  for (int j = 0; ok && j < n_; ++j) {
    ok = Lp[j + 1] > Lp[j] && Li[Lp[j]] == j && Lx[Lp[j]] > 0.0;
    if (!ok) break;
    y(j) /= Lx[Lp[j]];  // d = L^-1 J^T b, column by column
    for (long k = Lp[j] + 1; k < Lp[j + 1]; ++k) y(Li[k]) -= Lx[k] * y(j);
    if (j < tail_start_) {
      outer[j] = static_cast<int>(Lp[j] - Lp[0]);
      for (long k = Lp[j]; k < Lp[j + 1]; ++k) {
        inner[k - Lp[0]] = static_cast<int>(Li[k]);
        values[k - Lp[0]] = Lx[k];
      }
    } else {
      for (long k = Lp[j]; k < Lp[j + 1]; ++k) {
        T_(j - tail_start_, Li[k] - tail_start_) = Lx[k];
        ++tail_nnz_at_factorization_;
      }
    }
  }
  outer[tail_start_] = static_cast<int>(head_nnz);
  if (ok) {
    d_ = y;
    ok = d_.allFinite();
  }
  if (!ok) clear();
  return ok;
}

int SqrtInformation::addColumns(int count) {
  const int first = n_;
  reserveTail(tailSize() + count);
  const int t = tailSize();
  T_.block(0, t, t + count, count).setZero();
  T_.block(t, 0, count, t + count).setZero();
  n_ += count;
  if (d_.size() < n_) {  // geometric growth: a step's new columns cost O(1), not O(n)
    Eigen::VectorXd grown = Eigen::VectorXd::Zero(std::max<Eigen::Index>(n_, 2 * d_.size()));
    grown.head(first) = d_.head(first);
    d_.swap(grown);
  }
  d_.segment(first, count).setZero();
  return first;
}

void SqrtInformation::addRow(const int* cols, const double* values, int count, double rhs) {
  const int t = tailSize();
  if (row_.size() < t) row_.resize(std::max<Eigen::Index>(t, 2 * row_.size()));
  double* w = row_.data();
  int first = t;
  for (int k = 0; k < count; ++k) {
    const int c = cols[k] - tail_start_;
    if (c < 0 || c >= t) throw std::logic_error("SqrtInformation::addRow: column not in the tail");
    first = std::min(first, c);
  }
  std::fill(w + first, w + t, 0.0);  // the row is zero before its first column
  for (int k = 0; k < count; ++k) w[cols[k] - tail_start_] += values[k];
  double beta = rhs;
  double* d = d_.data() + tail_start_;
  for (int k = first; k < t; ++k) {
    const double b = w[k];
    if (b == 0.0) continue;
    double* r = T_.data() + static_cast<Eigen::Index>(k) * T_.cols();
    const double a = r[k];
    if (a == 0.0) {
      // Empty diagonal (a new variable): the rest of the row becomes row k of R.
      std::copy(w + k, w + t, r + k);
      d[k] = beta;
      return;
    }
    // Givens rotation zeroing w[k] against R(k, k): [c s; -s c] on (row k, new row).
    const double h = std::sqrt(a * a + b * b);  // whitened entries: no overflow
    const double c = a / h, s = b / h;
    for (int j = k; j < t; ++j) {
      const double rj = r[j], wj = w[j];
      r[j] = c * rj + s * wj;
      w[j] = c * wj - s * rj;
    }
    const double dk = d[k];
    d[k] = c * dk + s * beta;
    beta = c * beta - s * dk;
  }
  // What is left (beta) is the row's residual after elimination: it does not enter the solve.
}

void SqrtInformation::solveTail(Eigen::VectorXd* delta) const { solveLast(tailSize(), delta); }

void SqrtInformation::solveLast(int count, Eigen::VectorXd* delta) const {
  if (delta->size() < n_) delta->conservativeResize(n_);
  const int t = tailSize();
  if (count > t) throw std::logic_error("SqrtInformation::solveLast: more than the tail");
  double* x = delta->data() + tail_start_;
  const double* d = d_.data() + tail_start_;
  for (int i = t - 1; i >= t - count; --i) {
    const double* r = T_.data() + static_cast<Eigen::Index>(i) * T_.cols();
    double s = d[i];
    for (int j = i + 1; j < t; ++j) s -= r[j] * x[j];
    x[i] = s / r[i];
  }
}

void SqrtInformation::solveAll(Eigen::VectorXd* delta) const {
  solveTail(delta);
  double* x = delta->data();
  for (int i = tail_start_ - 1; i >= 0; --i) {
    double s = d_(i), diag = 0.0;
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(head_, i); it; ++it) {
      if (it.col() == i)
        diag = it.value();
      else
        s -= it.value() * x[it.col()];
    }
    x[i] = s / diag;
  }
}

void SqrtInformation::solveNormal(const Eigen::VectorXd& g, Eigen::VectorXd* x) const {
  if (g.size() != n_) throw std::invalid_argument("SqrtInformation::solveNormal: size");
  // R^T y = g row by row of R (row k of R is column k of R^T): y_k, then g_j -= R_kj y_k.
  Eigen::VectorXd y = g;
  for (int k = 0; k < tail_start_; ++k) {
    double diag = 0.0;
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(head_, k); it; ++it)
      if (it.col() == k) diag = it.value();
    const double yk = y(k) / diag;
    y(k) = yk;
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(head_, k); it; ++it)
      if (it.col() > k) y(it.col()) -= it.value() * yk;
  }
  const int t = tailSize();
  double* yt = y.data() + tail_start_;
  for (int k = 0; k < t; ++k) {
    const double* r = T_.data() + static_cast<Eigen::Index>(k) * T_.cols();
    const double yk = yt[k] / r[k];
    yt[k] = yk;
    for (int j = k + 1; j < t; ++j) yt[j] -= r[j] * yk;
  }
  // Then R x = y: the ordinary back substitution with y as the right-hand side.
  x->resize(n_);
  for (int i = t - 1; i >= 0; --i) {
    const double* r = T_.data() + static_cast<Eigen::Index>(i) * T_.cols();
    double s = yt[i];
    for (int j = i + 1; j < t; ++j) s -= r[j] * (*x)(tail_start_ + j);
    (*x)(tail_start_ + i) = s / r[i];
  }
  for (int i = tail_start_ - 1; i >= 0; --i) {
    double s = y(i), diag = 0.0;
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(head_, i); it; ++it) {
      if (it.col() == i)
        diag = it.value();
      else
        s -= it.value() * (*x)(it.col());
    }
    (*x)(i) = s / diag;
  }
}

void SqrtInformation::setSolution(const Eigen::VectorXd& delta) {
  if (delta.size() < n_) throw std::invalid_argument("SqrtInformation::setSolution: size");
  for (int i = 0; i < tail_start_; ++i) {
    double s = 0.0;
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(head_, i); it; ++it)
      s += it.value() * delta(it.col());
    d_(i) = s;
  }
  const int t = tailSize();
  for (int i = 0; i < t; ++i) {
    const double* r = T_.data() + static_cast<Eigen::Index>(i) * T_.cols();
    double s = 0.0;
    for (int j = i; j < t; ++j) s += r[j] * delta(tail_start_ + j);
    d_(tail_start_ + i) = s;
  }
}

long long SqrtInformation::nonZeros() const {
  const long long t = tailSize();
  return static_cast<long long>(head_.nonZeros()) + t * (t + 1) / 2;
}

}  // namespace ocslam::batch
