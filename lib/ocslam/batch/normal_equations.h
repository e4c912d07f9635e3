#pragma once
// NormalEquations: the batch step's linear system H delta = g (H = J^T J, g = J^T b of the
// whitened Jacobian J delta = b) assembled straight from the factors' Jacobian blocks into a
// fixed sparse pattern, and its Cholesky factor L L^T = H by CHOLMOD, in the caller's column
// order (docs/estimators.md, "Incremental smoothing (isam-like)"):
//   - setPattern(): once per ordering, the block pattern of H's upper triangle (one block per
//     pair of variables sharing a factor), CHOLMOD's symbolic analysis (elimination tree,
//     column counts, supernodes) of that pattern;
//   - per Gauss-Newton iteration: add every factor's blocks (addFactor), factorize() (numeric
//     only: the symbolic analysis is reused), solve();
//   - once per batch step: exportFactor() hands R = L^T and d = L^-1 g to the square-root
//     information factor (batch/sparse_sqrt_information.h) for the incremental updates.
// A Cholesky of J^T J squares J's condition number; docs/estimators.md explains why the stiff
// lateral sigma does not spoil the estimate (the Gauss-Newton fixed point is J^T r = 0 whatever
// the factor's rounding) and how much it changes the recovered marginals.

#include <Eigen/Core>
#include <memory>
#include <utility>
#include <vector>

#include "ocslam/batch/sparse_sqrt_information.h"

namespace ocslam::batch {

class NormalEquations {
 public:
  NormalEquations();
  ~NormalEquations();
  NormalEquations(const NormalEquations&) = delete;
  NormalEquations& operator=(const NormalEquations&) = delete;

  /// The variables' first columns and sizes (blocks in column order, contiguous from column 0)
  /// and the factors' variable pairs (block indices; -1 for none or a constant variable).
  /// Builds the pattern and runs the symbolic analysis. Returns false if CHOLMOD fails.
  /// Without `analyse`, only the gradient g can be assembled (no factorisation).
  bool setPattern(const std::vector<int>& block_col, const std::vector<int>& block_dim,
                  const std::vector<std::pair<int, int>>& factor_blocks, bool analyse = true);

  /// Zeroes g, and H unless `gradient_only`, before a new linearisation.
  void clear(bool gradient_only = false);
  /// Adds factor f's rows: J_a (rows x dim(a), row-major), J_b likewise (ignored if the
  /// factor's second block is -1), and b (rows), to g and, unless `gradient_only`, to H.
  void addFactor(int f, int rows, const double* Ja, const double* Jb, const double* b,
                 bool gradient_only = false);
  /// g = J^T b of the last assembly.
  const Eigen::VectorXd& gradient() const { return g_; }
  /// Numeric Cholesky of H on the analysed pattern. False if H is not positive definite.
  bool factorize();
  /// delta = H^-1 g from the last factorisation (delta sized to the columns).
  void solve(Eigen::VectorXd* delta);
  /// R = L^T and d = L^-1 g of the last factorisation into `R` (tail from tail_start, its
  /// first chain_columns one chain group: SqrtInformation::factorize).
  bool exportFactor(int tail_start, int chain_columns, SqrtInformation* R);

  int columns() const { return n_; }
  long long factorNonZeros() const;

 private:
  struct Cholmod;  // CHOLMOD's common, matrix and factor (normal_equations.cpp)
  std::unique_ptr<Cholmod> cm_;
  int n_ = 0;
  std::vector<int> block_col_, block_dim_;
  /// Per factor: offsets in each column of H's values for (a, a), (b, b), (min, max) blocks.
  struct FactorSlots {
    int a = -1, b = -1;
    int aa = -1, bb = -1, ab = -1;  ///< the blocks' offsets within their columns of H
    bool a_first = true;            ///< block a's columns come before b's
    bool swapped = false;           ///< the factor's first variable is constant: its Jacobians swap
  };
  std::vector<FactorSlots> slots_;
  std::vector<long> Hp_;
  std::vector<long> Hi_;
  std::vector<double> Hx_;
  Eigen::VectorXd g_;
};

}  // namespace ocslam::batch
