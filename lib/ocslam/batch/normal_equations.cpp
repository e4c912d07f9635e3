#include "ocslam/batch/normal_equations.h"

#include <cholmod.h>

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <type_traits>

namespace ocslam::batch {

static_assert(std::is_same_v<SuiteSparse_long, long>, "CHOLMOD's long indices are long");

struct NormalEquations::Cholmod {
  cholmod_common cc{};
  cholmod_sparse A{};
  cholmod_factor* L = nullptr;
  Cholmod() { cholmod_l_start(&cc); }
  ~Cholmod() {
    cholmod_l_free_factor(&L, &cc);
    cholmod_l_finish(&cc);
  }
};

NormalEquations::NormalEquations() : cm_(std::make_unique<Cholmod>()) {}
NormalEquations::~NormalEquations() = default;

bool NormalEquations::setPattern(const std::vector<int>& block_col,
                                 const std::vector<int>& block_dim,
                                 const std::vector<std::pair<int, int>>& factor_blocks,
                                 bool analyse) {
  const int nb = static_cast<int>(block_col.size());
  if (block_dim.size() != block_col.size())
    throw std::invalid_argument("NormalEquations::setPattern: inconsistent blocks");
  block_col_ = block_col;
  block_dim_ = block_dim;
  n_ = 0;
  for (int c = 0; c < nb; ++c) {
    if (block_col[c] != n_) throw std::invalid_argument("NormalEquations: blocks not contiguous");
    n_ += block_dim[c];
  }
  // Row blocks of each column block (upper triangle: row block's columns before the column
  // block's), the column block itself last.
  std::vector<std::vector<int>> above(nb);
  for (const auto& [a, b] : factor_blocks) {
    if (a < 0 || b < 0) continue;
    if (a == b) continue;
    const int lo = block_col[a] < block_col[b] ? a : b, hi = lo == a ? b : a;
    above[hi].push_back(lo);
  }
  // Position of each row block within its column block's columns.
  std::vector<std::vector<std::pair<int, int>>> pos(nb);  // (row block, offset), sorted
  std::vector<int> diag_pos(nb, 0);
  Hp_.assign(static_cast<std::size_t>(n_) + 1, 0);
  for (int c = 0; c < nb; ++c) {
    auto& list = above[c];
    std::sort(list.begin(), list.end(), [&](int x, int y) { return block_col[x] < block_col[y]; });
    list.erase(std::unique(list.begin(), list.end()), list.end());
    int off = 0;
    pos[c].reserve(list.size());
    for (int rb : list) {
      pos[c].emplace_back(rb, off);
      off += block_dim[rb];
    }
    diag_pos[c] = off;
    for (int k = 0; k < block_dim[c]; ++k)
      Hp_[block_col[c] + k + 1] = Hp_[block_col[c] + k] + off + k + 1;
  }
  const long nnz = Hp_[n_];
  Hi_.resize(static_cast<std::size_t>(nnz));
  Hx_.assign(static_cast<std::size_t>(nnz), 0.0);
  for (int c = 0; c < nb; ++c)
    for (int k = 0; k < block_dim[c]; ++k) {
      long* rows = Hi_.data() + Hp_[block_col[c] + k];
      for (const auto& [rb, off] : pos[c])
        for (int r = 0; r < block_dim[rb]; ++r) rows[off + r] = block_col[rb] + r;
      for (int r = 0; r <= k; ++r) rows[diag_pos[c] + r] = block_col[c] + r;
    }
  auto offsetOf = [&](int column_block, int row_block) {
    const auto& list = pos[column_block];
    const auto it = std::lower_bound(
        list.begin(), list.end(), row_block,
        [&](const std::pair<int, int>& e, int rb) { return block_col[e.first] < block_col[rb]; });
    return it->second;
  };
  slots_.assign(factor_blocks.size(), FactorSlots{});
  for (std::size_t f = 0; f < factor_blocks.size(); ++f) {
    auto [a, b] = factor_blocks[f];
    if (a < 0) std::swap(a, b);
    FactorSlots& s = slots_[f];
    s.swapped = factor_blocks[f].first < 0;
    s.a = a;
    s.b = b == a ? -1 : b;
    if (a >= 0) s.aa = diag_pos[a];
    if (s.b >= 0) {
      s.bb = diag_pos[s.b];
      s.a_first = block_col[a] < block_col[s.b];
      s.ab = s.a_first ? offsetOf(s.b, a) : offsetOf(a, s.b);
    }
  }
  g_.setZero(n_);

  cholmod_common& cc = cm_->cc;
  cholmod_l_free_factor(&cm_->L, &cc);
  if (!analyse) return true;
  cholmod_sparse& A = cm_->A;
  A = cholmod_sparse{};
  A.nrow = A.ncol = static_cast<std::size_t>(n_);
  A.nzmax = static_cast<std::size_t>(nnz);
  A.p = Hp_.data();
  A.i = Hi_.data();
  A.x = Hx_.data();
  A.stype = 1;  // the upper triangle holds H
  A.itype = CHOLMOD_LONG;
  A.xtype = CHOLMOD_REAL;
  A.dtype = CHOLMOD_DOUBLE;
  A.sorted = 1;
  A.packed = 1;
  cc.nmethods = 1;  // the caller's order (CCOLAMD's), no postordering
  cc.method[0].ordering = CHOLMOD_NATURAL;
  cc.postorder = 0;
  cc.final_ll = 1;
  // Simplicial: the supernodes here are small (the pose chain, a landmark block of a few
  // hundred columns), where a BLAS call per supernode costs more than the arithmetic
  // (measured: docs/performance.md).
  cc.supernodal = CHOLMOD_SIMPLICIAL;
  cm_->L = cholmod_l_analyze(&A, &cc);
  if (cm_->L == nullptr) return false;
  const long* perm = static_cast<const long*>(cm_->L->Perm);
  for (int j = 0; perm != nullptr && j < n_; ++j)
    if (perm[j] != j) return false;
  return true;
}

void NormalEquations::clear(bool gradient_only) {
  if (!gradient_only) std::fill(Hx_.begin(), Hx_.end(), 0.0);
  g_.setZero(n_);
}

void NormalEquations::addFactor(int f, int rows, const double* Ja, const double* Jb,
                                const double* b, bool gradient_only) {
  const FactorSlots& s = slots_[static_cast<std::size_t>(f)];
  if (s.a < 0) return;
  // A constant first variable: the slots swapped a and b; so do the Jacobians.
  if (s.swapped) std::swap(Ja, Jb);
  const int a = s.a, bb = s.b;
  double* H = Hx_.data();
  // A variable's diagonal block J^T J (upper triangle, at `offset` in its columns) and J^T b.
  const auto addDiagonal = [&](int var, const double* J, int offset) {
    const int d = block_dim_[var], c = block_col_[var];
    for (int k = 0; k < d; ++k) {
      double* col = H + Hp_[c + k] + offset;
      for (int r = 0; !gradient_only && r <= k; ++r) {
        double acc = 0.0;
        for (int i = 0; i < rows; ++i) acc += J[i * d + r] * J[i * d + k];
        col[r] += acc;
      }
      double acc = 0.0;
      for (int i = 0; i < rows; ++i) acc += J[i * d + k] * b[i];
      g_(c + k) += acc;
    }
  };
  addDiagonal(a, Ja, s.aa);
  if (bb < 0) return;
  addDiagonal(bb, Jb, s.bb);
  const int da = block_dim_[a], ca = block_col_[a];
  const int db = block_dim_[bb], cb = block_col_[bb];
  if (gradient_only) return;
  // The off-diagonal block: rows of the earlier block, columns of the later one.
  const double* Jlo = s.a_first ? Ja : Jb;
  const double* Jhi = s.a_first ? Jb : Ja;
  const int dlo = s.a_first ? da : db, dhi = s.a_first ? db : da;
  const int chi = s.a_first ? cb : ca;
  for (int k = 0; k < dhi; ++k) {
    double* col = H + Hp_[chi + k] + s.ab;
    for (int r = 0; r < dlo; ++r) {
      double acc = 0.0;
      for (int i = 0; i < rows; ++i) acc += Jlo[i * dlo + r] * Jhi[i * dhi + k];
      col[r] += acc;
    }
  }
}

bool NormalEquations::factorize() {
  cholmod_common& cc = cm_->cc;
  if (cm_->L == nullptr) return false;
  // A factor converted to simplicial form by exportFactor keeps its pattern; CHOLMOD then
  // refactorises it as such.
  if (!cholmod_l_factorize(&cm_->A, cm_->L, &cc)) return false;
  return cc.status == CHOLMOD_OK && cm_->L->minor == static_cast<std::size_t>(n_);
}

void NormalEquations::solve(Eigen::VectorXd* delta) {
  cholmod_common& cc = cm_->cc;
  auto solveWith = [&](Eigen::VectorXd& rhs, double* x) {
    cholmod_dense B{};
    B.nrow = B.d = B.nzmax = static_cast<std::size_t>(n_);
    B.ncol = 1;
    B.x = rhs.data();
    B.xtype = CHOLMOD_REAL;
    B.dtype = CHOLMOD_DOUBLE;
    cholmod_dense* X = cholmod_l_solve(CHOLMOD_A, cm_->L, &B, &cc);
    if (X == nullptr) return false;
    std::copy(static_cast<const double*>(X->x), static_cast<const double*>(X->x) + n_, x);
    cholmod_l_free_dense(&X, &cc);
    return true;
  };
  delta->resize(n_);
  if (!solveWith(g_, delta->data())) delta->setConstant(std::numeric_limits<double>::quiet_NaN());
}

bool NormalEquations::exportFactor(int tail_start, int chain_columns, SqrtInformation* R) {
  cholmod_common& cc = cm_->cc;
  cholmod_factor* L = cm_->L;
  if (L == nullptr || L->minor != static_cast<std::size_t>(n_)) return false;
  // Simplicial, packed, monotonic LL^T: column j (diagonal first) is row j of R = L^T.
  if (!cholmod_l_change_factor(CHOLMOD_REAL, 1, 0, 1, 1, L, &cc)) return false;
  return R->setFromCholesky(n_, tail_start, chain_columns, static_cast<const long*>(L->p),
                            static_cast<const long*>(L->i), static_cast<const double*>(L->x), g_);
}

long long NormalEquations::factorNonZeros() const {
  return cm_->L == nullptr ? 0 : static_cast<long long>(cm_->cc.lnz);
}

}  // namespace ocslam::batch
