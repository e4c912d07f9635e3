#include "ocslam/batch/sparse_sqrt_information.h"

#include <cholmod.h>
#include <malloc.h>  // malloc_usable_size (glibc)

#include <SuiteSparseQR.hpp>
#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace ocslam::batch {

namespace {

// SuiteSparse's allocations at a fixed alignment, so that repeated runs in one process are
// bit-identical. SuiteSparseQR's Householder fronts live in workspace it allocates itself, and
// the BLAS under it need not give the same bits for the same numbers at another address: ATLAS'
// dnrm2 (called by LAPACK's dlarfg for every Householder vector) differs by an ulp for some
// vectors at addresses 0 and 8, 16 or 24 mod 32. With glibc's malloc (16-byte alignment) those
// addresses depend on the heap's history, which a second run in the same process does not share
// with the first (nor a run after another estimator's, or one with other options); the stiff
// lateral sigma then carries that ulp of R to about 1e-9 in the estimate. Every block starting on
// a 32-byte boundary makes the fronts' addresses mod 32 (offsets within SuiteSparse's blocks) a
// function of the problem alone. (64 would also cover kernels that align to cache lines, but
// costs glibc more peak memory.)
constexpr std::size_t kSuiteSparseAlignment = 32;

void* alignedMalloc(std::size_t size) {
  const std::size_t rounded = (std::max<std::size_t>(size, 1) + kSuiteSparseAlignment - 1) /
                              kSuiteSparseAlignment * kSuiteSparseAlignment;
  if (rounded < size) return nullptr;  // overflow
  return std::aligned_alloc(kSuiteSparseAlignment, rounded);
}

void* alignedCalloc(std::size_t count, std::size_t size) {
  if (size != 0 && count > std::numeric_limits<std::size_t>::max() / size) return nullptr;
  void* p = alignedMalloc(count * size);
  if (p != nullptr) std::memset(p, 0, count * size);
  return p;
}

bool aligned(const void* p) {
  return reinterpret_cast<std::uintptr_t>(p) % kSuiteSparseAlignment == 0;
}

void* alignedRealloc(void* old, std::size_t size) {
  if (old == nullptr) return alignedMalloc(size);
  const std::size_t old_size = malloc_usable_size(old);
  if (aligned(old) && size <= old_size) return old;  // shrinking: in place
  void* p = alignedMalloc(size);
  if (p == nullptr) return nullptr;  // `old` stays valid, as realloc's
  std::memcpy(p, old, std::min(size, old_size));
  std::free(old);
  return p;
}

// Installed when the program starts, before any thread can be inside SuiteSparse. `free` stays
// the C library's: Ceres frees some of SuiteSparse's results with it, and it releases these
// blocks too.
const bool kSuiteSparseAligned = [] {
  SuiteSparse_config.malloc_func = alignedMalloc;
  SuiteSparse_config.calloc_func = alignedCalloc;
  SuiteSparse_config.realloc_func = alignedRealloc;
  return true;
}();

}  // namespace

namespace {

constexpr int kHead = INT_MIN;  // where_ of a head column

/// The Givens rotation [c s; -s c] that zeroes b against a (whitened entries: no overflow).
inline void givens(double a, double b, double* c, double* s) {
  const double h = std::sqrt(a * a + b * b);
  *c = a / h;
  *s = b / h;
}

/// Applies [c s; -s c] to (r, w) over [0, count).
inline void rotate(double c, double s, double* r, double* w, int count) {
  for (int j = 0; j < count; ++j) {
    const double rj = r[j], wj = w[j];
    r[j] = c * rj + s * wj;
    w[j] = c * wj - s * rj;
  }
}

}  // namespace

void SqrtInformation::clear() {
  n_ = 0;
  tail_start_ = 0;
  head_.resize(0, 0);
  where_.clear();
  groups_.clear();
  nc_ = 0;
  chain_id_.clear();
  chain_group_.clear();
  nb_ = 0;
  block_id_.clear();
  tail_nnz_at_factorization_ = 0;
}

void SqrtInformation::growD(int n) {
  if (d_.size() >= n) return;
  // Geometric growth: a step's new columns cost O(1), not O(n).
  Eigen::VectorXd grown = Eigen::VectorXd::Zero(std::max<Eigen::Index>(n, 2 * d_.size()));
  grown.head(d_.size()) = d_;
  d_.swap(grown);
}

void SqrtInformation::reserveChain(int rows) {
  if (chain_win_.rows() >= rows && chain_win_.cols() == kWindow) return;
  const int cap = std::max<int>(rows, std::max<int>(16, 2 * static_cast<int>(chain_win_.rows())));
  RowMajorMatrix win(cap, kWindow), blk(cap, block_.cols());
  if (nc_ > 0) {
    win.topRows(nc_) = chain_win_.topRows(nc_);
    blk.topLeftCorner(nc_, nb_) = chain_block_.topLeftCorner(nc_, nb_);
  }
  chain_win_.swap(win);
  chain_block_.swap(blk);
}

void SqrtInformation::reserveBlock(int cols) {
  if (block_.cols() >= cols) return;
  const int cap = std::max<int>(cols, std::max<int>(16, 3 * static_cast<int>(block_.cols()) / 2));
  RowMajorMatrix blk(cap, cap), cb(chain_win_.rows(), cap);
  if (nb_ > 0) blk.topLeftCorner(nb_, nb_) = block_.topLeftCorner(nb_, nb_);
  if (nc_ > 0 && nb_ > 0) cb.topLeftCorner(nc_, nb_) = chain_block_.topLeftCorner(nc_, nb_);
  block_.swap(blk);
  chain_block_.swap(cb);
  xb_.resize(cap);
  wb_.resize(cap);
}

int SqrtInformation::windowWidth(int g) const {
  const int next = g + 1 < static_cast<int>(groups_.size()) ? groups_[g + 1].dim : 0;
  return groups_[g].dim + next;
}

void SqrtInformation::startFactor(int n, int tail_start, int chain_columns) {
  if (chain_columns < 0 || chain_columns > 3 || chain_columns > n - tail_start)
    throw std::invalid_argument("SqrtInformation: a chain group has 0 to 3 tail columns");
  clear();
  n_ = n;
  tail_start_ = tail_start;
  growD(n_);
  d_.head(n_).setZero();
  where_.assign(n_, kHead);
  // Capacity first (nothing to copy: the factor is empty), then the sizes.
  reserveBlock(n_ - tail_start_ - chain_columns);
  reserveChain(chain_columns);
  if (chain_columns > 0) {
    groups_.push_back({0, chain_columns});
    nc_ = chain_columns;
  }
  nb_ = n_ - tail_start_ - nc_;
  for (int p = 0; p < nc_; ++p) {
    chain_id_.push_back(tail_start_ + p);
    chain_group_.push_back(0);
    where_[tail_start_ + p] = -(p + 1);
  }
  for (int q = 0; q < nb_; ++q) {
    block_id_.push_back(tail_start_ + nc_ + q);
    where_[tail_start_ + nc_ + q] = q;
  }
  if (nc_ > 0) {
    chain_win_.topRows(nc_).setZero();
    chain_block_.topLeftCorner(nc_, nb_).setZero();
  }
  block_.topLeftCorner(nb_, nb_).setZero();
}

void SqrtInformation::setFactorTailEntry(int i, int j, double value) {
  // Right after a factorisation the chain is one group, ids tail_start .. tail_start + nc_ - 1,
  // and the block follows in id order.
  const int chain_end = tail_start_ + nc_;
  if (i < chain_end) {
    const int p = i - tail_start_;
    if (j < chain_end)
      window(p)[j - tail_start_] = value;
    else
      chainBlock(p)[j - chain_end] = value;
  } else {
    blockRow(i - chain_end)[j - chain_end] = value;
  }
}

bool SqrtInformation::factorize(const Eigen::SparseMatrix<double>& J, const Eigen::VectorXd& b,
                                int tail_start, int chain_columns) {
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
    startFactor(n, tail_start, chain_columns);
    d_.head(n_) = Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(C->x), n_);
    const Long* Rp = static_cast<const Long*>(Rs->p);
    const Long* Ri = static_cast<const Long*>(Rs->i);
    const double* Rx = static_cast<const double*>(Rs->x);
    // Head rows (row-major, from triplets: linear in the non-zeros); the tail's chain rows and
    // block straight from R's columns.
    head_entries_.clear();
    int diagonals = 0;  // non-zero diagonal entries: all n of them for a full-rank R
    for (int j = 0; j < n_; ++j)
      for (Long k = Rp[j]; k < Rp[j + 1]; ++k) {
        const int i = static_cast<int>(Ri[k]);
        if (i == j && Rx[k] != 0.0) ++diagonals;
        if (i < tail_start_)
          head_entries_.emplace_back(i, j, Rx[k]);
        else
          setFactorTailEntry(i, j, Rx[k]);
      }
    head_.resize(tail_start_, n_);
    head_.setFromTriplets(head_entries_.begin(), head_entries_.end());
    tail_nnz_at_factorization_ = tailNonZeros();
    ok = diagonals == n_ && d_.head(n_).allFinite();
  }
  cholmod_l_free_dense(&C, &cc);
  cholmod_l_free_sparse(&Rs, &cc);
  if (E != nullptr) cholmod_l_free(static_cast<std::size_t>(n), sizeof(Long), E, &cc);
  cholmod_l_finish(&cc);
  if (!ok) clear();
  return ok;
}

bool SqrtInformation::factorizeNormal(const Eigen::SparseMatrix<double>& J,
                                      const Eigen::VectorXd& b, int tail_start, int chain_columns) {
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
    ok = setFromCholesky(n, tail_start, chain_columns, static_cast<const Long*>(L->p),
                         static_cast<const Long*>(L->i), static_cast<const double*>(L->x), y);
  cholmod_l_free_factor(&L, &cc);
  cholmod_l_finish(&cc);
  if (!ok) clear();
  return ok;
}

bool SqrtInformation::setFromCholesky(int n, int tail_start, int chain_columns, const long* Lp,
                                      const long* Li, const double* Lx, const Eigen::VectorXd& g) {
  if (tail_start < 0 || tail_start > n || g.size() != n)
    throw std::invalid_argument("SqrtInformation::setFromCholesky: inconsistent sizes");
  Eigen::VectorXd y = g;
  startFactor(n, tail_start, chain_columns);
  // Column j of L is row j of R: the head's rows are L's first columns as they stand
  // (compressed rows), the tail's are copied into the chain rows and the block.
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
      for (long k = Lp[j]; k < Lp[j + 1]; ++k)
        setFactorTailEntry(j, static_cast<int>(Li[k]), Lx[k]);
    }
  }
  outer[tail_start_] = static_cast<int>(head_nnz);
  if (ok) {
    d_.head(n_) = y;
    ok = y.allFinite();
    tail_nnz_at_factorization_ = tailNonZeros();
  }
  if (!ok) clear();
  return ok;
}

int SqrtInformation::addColumns(int count, Part part) {
  if (count < 1) throw std::invalid_argument("SqrtInformation::addColumns: count < 1");
  const int first = n_;
  n_ += count;
  growD(n_);
  d_.segment(first, count).setZero();
  where_.resize(n_, kHead);
  if (part == Part::kChain) {
    if (count > 3) throw std::invalid_argument("SqrtInformation: a chain group has 1 to 3 columns");
    const int g = static_cast<int>(groups_.size());
    groups_.push_back({nc_, count});
    reserveChain(nc_ + count);
    for (int k = 0; k < count; ++k) {
      const int p = nc_ + k;
      chain_id_.push_back(first + k);
      chain_group_.push_back(g);
      where_[first + k] = -(p + 1);
      std::fill(window(p), window(p) + kWindow, 0.0);
      std::fill(chainBlock(p), chainBlock(p) + nb_, 0.0);
    }
    nc_ += count;
    return first;
  }
  reserveBlock(nb_ + count);
  for (int k = 0; k < count; ++k) {
    const int q = nb_ + k;
    block_id_.push_back(first + k);
    where_[first + k] = q;
    for (int r = 0; r < q; ++r) blockRow(r)[q] = 0.0;
    std::fill(blockRow(q), blockRow(q) + q + 1, 0.0);
    for (int p = 0; p < nc_; ++p) chainBlock(p)[q] = 0.0;
  }
  nb_ += count;
  return first;
}

void SqrtInformation::addRow(const int* cols, const double* values, int count, double rhs) {
  // The row split into its chain part (a window from the first group it touches) and its
  // block part (dense over the block).
  std::fill(wb_.data(), wb_.data() + nb_, 0.0);
  double win[kWindow] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  int g_first = INT_MAX, g_last = -1, q_first = nb_;
  for (int k = 0; k < count; ++k) {
    const int id = cols[k];
    if (id < tail_start_ || id >= n_)
      throw std::logic_error("SqrtInformation::addRow: column not in the tail");
    const int w = where_[id];
    if (w >= 0) {
      wb_[w] += values[k];
      q_first = std::min(q_first, w);
    } else {
      const int g = chain_group_[-w - 1];
      g_first = std::min(g_first, g);
      g_last = std::max(g_last, g);
    }
  }
  if (g_last >= 0) {
    if (g_last - g_first > 1)
      throw std::logic_error("SqrtInformation::addRow: chain columns beyond two adjacent groups");
    for (int k = 0; k < count; ++k) {
      const int w = where_[cols[k]];
      if (w < 0) win[-w - 1 - groups_[g_first].first] += values[k];
    }
  }
  double beta = rhs;
  double* d = d_.data();
  const int G = static_cast<int>(groups_.size());
  for (int g = g_last >= 0 ? g_first : G; g < G; ++g) {
    const int dim = groups_[g].dim, width = windowWidth(g);
    for (int k = 0; k < dim; ++k) {
      const double b = win[k];
      if (b == 0.0) continue;
      const int p = groups_[g].first + k;
      double* r = window(p);
      double* rb = chainBlock(p);
      const double a = r[k];
      if (a == 0.0) {
        // Empty diagonal (a new variable): the rest of the row becomes this row of R.
        std::copy(win + k, win + width, r + k);
        std::copy(wb_.data(), wb_.data() + nb_, rb);
        d[chain_id_[p]] = beta;
        return;
      }
      double c, s;
      givens(a, b, &c, &s);
      rotate(c, s, r + k, win + k, width - k);
      rotate(c, s, rb, wb_.data(), nb_);
      rotate(c, s, d + chain_id_[p], &beta, 1);
    }
    // The next group's entries become this window's first ones.
    for (int k = 0; k < kWindow; ++k) win[k] = k + dim < kWindow ? win[k + dim] : 0.0;
    q_first = 0;  // the chain rows' block parts are dense
  }
  double* w = wb_.data();
  while (q_first < nb_ && w[q_first] == 0.0) ++q_first;
  for (int q = q_first; q < nb_; ++q) {
    const double b = w[q];
    if (b == 0.0) continue;
    double* r = blockRow(q);
    const double a = r[q];
    if (a == 0.0) {
      std::copy(w + q, w + nb_, r + q);
      d[block_id_[q]] = beta;
      return;
    }
    double c, s;
    givens(a, b, &c, &s);
    rotate(c, s, r + q, w + q, nb_ - q);
    rotate(c, s, d + block_id_[q], &beta, 1);
  }
  // What is left (beta) is the row's residual after elimination: it does not enter the solve.
}

void SqrtInformation::solveChainRow(int p, const double* rhs, double* x) const {
  const int g = groupOf(p), first = groups_[g].first, width = windowWidth(g), k = p - first;
  const double* r = window(p);
  const double* rb = chainBlock(p);
  double s = rhs[chain_id_[p]];
  for (int j = k + 1; j < width; ++j) s -= r[j] * x[chain_id_[first + j]];
  for (int j = 0; j < nb_; ++j) s -= rb[j] * xb_[j];
  x[chain_id_[p]] = s / r[k];
}

void SqrtInformation::backSubstituteTrailing(int p0, int q0, const double* rhs, double* x) const {
  double* xb = xb_.data();
  for (int q = nb_ - 1; q >= q0; --q) {
    const double* r = blockRow(q);
    double s = rhs[block_id_[q]];
    for (int j = q + 1; j < nb_; ++j) s -= r[j] * xb[j];
    xb[q] = s / r[q];
    x[block_id_[q]] = xb[q];
  }
  for (int p = nc_ - 1; p >= p0; --p) solveChainRow(p, rhs, x);
}

void SqrtInformation::backSubstitute(const double* rhs, double* x, bool all) const {
  backSubstituteTrailing(0, 0, rhs, x);
  if (!all) return;
  for (int i = tail_start_ - 1; i >= 0; --i) {
    double s = rhs[i], diag = 0.0;
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(head_, i); it; ++it) {
      if (it.col() == i)
        diag = it.value();
      else
        s -= it.value() * x[it.col()];
    }
    x[i] = s / diag;
  }
}

void SqrtInformation::solveTail(Eigen::VectorXd* delta) const {
  if (delta->size() < n_) delta->conservativeResize(n_);
  backSubstitute(d_.data(), delta->data(), false);
}

void SqrtInformation::solveNewestGroup(Eigen::VectorXd* delta) const {
  if (delta->size() < n_) delta->conservativeResize(n_);
  if (groups_.empty()) return;
  double* x = delta->data();
  for (int q = 0; q < nb_; ++q) xb_[q] = x[block_id_[q]];
  const Group& g = groups_.back();
  for (int p = g.first + g.dim - 1; p >= g.first; --p) solveChainRow(p, d_.data(), x);
}

void SqrtInformation::solveTrailing(int first, Eigen::VectorXd* delta) const {
  if (first < tail_start_ || first >= n_)
    throw std::logic_error("SqrtInformation::solveTrailing: column not in the tail");
  const int w = where_[first];
  int p0 = nc_, q0 = 0;
  if (w >= 0) {
    q0 = w;
  } else {
    p0 = -w - 1;
    if (groups_[groupOf(p0)].first != p0)
      throw std::logic_error("SqrtInformation::solveTrailing: not a chain group's first column");
  }
  if (delta->size() < n_) delta->conservativeResize(n_);
  backSubstituteTrailing(p0, q0, d_.data(), delta->data());
}

void SqrtInformation::solveAll(Eigen::VectorXd* delta) const {
  if (delta->size() < n_) delta->conservativeResize(n_);
  backSubstitute(d_.data(), delta->data(), true);
}

void SqrtInformation::solveNormal(const Eigen::VectorXd& g, Eigen::VectorXd* x) const {
  if (g.size() != n_) throw std::invalid_argument("SqrtInformation::solveNormal: size");
  // R^T y = g in the elimination order, row by row of R (row k of R is column k of R^T): y_k,
  // then g_j -= R_kj y_k.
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
  double* yb = xb_.data();  // the block's entries of y, by position
  for (int q = 0; q < nb_; ++q) yb[q] = y(block_id_[q]);
  for (int p = 0; p < nc_; ++p) {
    const int grp = groupOf(p), first = groups_[grp].first, width = windowWidth(grp);
    const int k = p - first;
    const double* r = window(p);
    const double* rb = chainBlock(p);
    const double yk = y(chain_id_[p]) / r[k];
    y(chain_id_[p]) = yk;
    for (int j = k + 1; j < width; ++j) y(chain_id_[first + j]) -= r[j] * yk;
    for (int j = 0; j < nb_; ++j) yb[j] -= rb[j] * yk;
  }
  for (int q = 0; q < nb_; ++q) {
    const double* r = blockRow(q);
    const double yq = yb[q] / r[q];
    yb[q] = yq;
    for (int j = q + 1; j < nb_; ++j) yb[j] -= r[j] * yq;
  }
  for (int q = 0; q < nb_; ++q) y(block_id_[q]) = yb[q];
  // Then R x = y: the ordinary back substitution with y as the right-hand side.
  x->resize(n_);
  backSubstitute(y.data(), x->data(), true);
}

void SqrtInformation::setSolution(const Eigen::VectorXd& delta) {
  if (delta.size() < n_) throw std::invalid_argument("SqrtInformation::setSolution: size");
  for (int i = 0; i < tail_start_; ++i) {
    double s = 0.0;
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(head_, i); it; ++it)
      s += it.value() * delta(it.col());
    d_(i) = s;
  }
  for (int q = 0; q < nb_; ++q) xb_[q] = delta(block_id_[q]);
  for (int p = 0; p < nc_; ++p) {
    const int grp = groupOf(p), first = groups_[grp].first, width = windowWidth(grp);
    const double* r = window(p);
    const double* rb = chainBlock(p);
    double s = 0.0;
    for (int j = p - first; j < width; ++j) s += r[j] * delta(chain_id_[first + j]);
    for (int j = 0; j < nb_; ++j) s += rb[j] * xb_[j];
    d_(chain_id_[p]) = s;
  }
  for (int q = 0; q < nb_; ++q) {
    const double* r = blockRow(q);
    double s = 0.0;
    for (int j = q; j < nb_; ++j) s += r[j] * xb_[j];
    d_(block_id_[q]) = s;
  }
}

Eigen::MatrixXd SqrtInformation::trailingFactor(int first, std::vector<int>* columns) const {
  if (first < tail_start_ || first >= n_)
    throw std::logic_error("SqrtInformation::trailingFactor: column not in the tail");
  const int w = where_[first];
  int p0 = nc_, q0 = 0;
  if (w >= 0) {
    q0 = w;
  } else {
    p0 = -w - 1;
    if (groups_[groupOf(p0)].first != p0)
      throw std::logic_error("SqrtInformation::trailingFactor: not a chain group's first column");
  }
  const int mc = nc_ - p0, mb = nb_ - q0, m = mc + mb;
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(m, m);
  for (int p = p0; p < nc_; ++p) {
    const int grp = groupOf(p), start = groups_[grp].first, width = windowWidth(grp);
    const double* r = window(p);
    const double* rb = chainBlock(p);
    for (int j = p - start; j < width; ++j) T(p - p0, start + j - p0) = r[j];
    for (int j = 0; j < nb_; ++j) T(p - p0, mc + j) = rb[j];
  }
  for (int q = q0; q < nb_; ++q) {
    const double* r = blockRow(q);
    for (int j = q; j < nb_; ++j) T(mc + q - q0, mc + j - q0) = r[j];
  }
  if (columns != nullptr) {
    columns->clear();
    for (int p = p0; p < nc_; ++p) columns->push_back(chain_id_[p]);
    for (int q = q0; q < nb_; ++q) columns->push_back(block_id_[q]);
  }
  return T;
}

long long SqrtInformation::tailNonZeros() const {
  long long nnz = static_cast<long long>(nb_) * (nb_ + 1) / 2;
  for (int p = 0; p < nc_; ++p) {
    const int grp = groupOf(p);
    nnz += windowWidth(grp) - (p - groups_[grp].first) + nb_;
  }
  return nnz;
}

long long SqrtInformation::nonZeros() const {
  return static_cast<long long>(head_.nonZeros()) + tailNonZeros();
}

}  // namespace ocslam::batch
