#pragma once
// SqrtInformation: the square-root information factor R (upper triangular, R^T R = J^T J) and
// its right-hand side d of a linearised least-squares problem J delta = b, kept in the form the
// incremental smoother needs (docs/estimators.md, "Incremental smoothing (isam-like)"):
//
//   columns [0, tail_start)  the head: the rows of R that no row added since the last
//                            factorisation can reach (sparse, frozen until the next one);
//   columns [tail_start, n)  the tail: the variables ordered last (landmarks, newest pose) and
//                            every variable added since, a dense upper triangle.
//
// Rows added incrementally may only touch tail columns; they are eliminated into the tail by
// Givens rotations (iSAM, Kaess et al. T-RO 2008, Section III), and a new variable enters at
// the end of the ordering. Because no new row reaches the head, the tail's solution is exact by
// back substitution over the tail alone.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

namespace ocslam::batch {

class SqrtInformation {
 public:
  /// Factorises J (m x n, columns already in elimination order) by sparse QR, J = Q R, with
  /// d = Q^T b. Columns >= tail_start form the dense tail. Returns false if J has not full
  /// column rank (R is then left empty).
  bool factorize(const Eigen::SparseMatrix<double>& J, const Eigen::VectorXd& b, int tail_start);
  /// The same R and d from the normal equations: the Cholesky factor L L^T = J^T J (CHOLMOD,
  /// simplicial, the caller's order kept), R = L^T, d = L^-1 J^T b. Squares J's condition
  /// number, so only for a well-conditioned J (no stiff direction). Returns false if J^T J is
  /// not positive definite (R is then left empty).
  bool factorizeNormal(const Eigen::SparseMatrix<double>& J, const Eigen::VectorXd& b,
                       int tail_start);

  /// Loads R = L^T and d from the lower-triangular Cholesky factor L L^T = J^T J in compressed
  /// columns, the diagonal first in each (CHOLMOD's simplicial packed layout), and
  /// d = L^-1 J^T b computed here from g = J^T b. Returns false (R left empty) if a diagonal
  /// entry is not positive or d is not finite.
  bool setFromCholesky(int n, int tail_start, const long* Lp, const long* Li, const double* Lx,
                       const Eigen::VectorXd& g);

  /// Empties the factor and makes every later column part of the tail (tail_start = 0).
  void clear();

  /// Appends `count` columns at the end of the ordering (zero rows until a row reaches them).
  /// Returns the first new column.
  int addColumns(int count);

  /// Eliminates the row  sum_k value_k delta_{col_k} = rhs  into the tail by Givens rotations.
  /// Every column must be >= tailStart(). Rotations that would meet an empty diagonal place the
  /// remaining row there instead.
  void addRow(const int* cols, const double* values, int count, double rhs);

  /// Back substitution over the tail: delta[c] for every c >= tailStart() (delta has size()).
  void solveTail(Eigen::VectorXd* delta) const;
  /// Back substitution over the last `count` columns only: exact whatever the rest, since R is
  /// upper triangular (the newest pose after a propagation).
  void solveLast(int count, Eigen::VectorXd* delta) const;
  /// Back substitution over the whole factor (head rows use the tail's solution).
  void solveAll(Eigen::VectorXd* delta) const;
  /// x = (R^T R)^-1 g: forward substitution with R^T, then back substitution with R (x sized to
  /// size()). The chord iterations of a batch step: a new gradient, this factor.
  void solveNormal(const Eigen::VectorXd& g, Eigen::VectorXd* x) const;
  /// Sets d = R delta, so that R's solution is `delta`: R keeps its linearisation (information)
  /// while the estimate it stands for moves to lin [+] delta.
  void setSolution(const Eigen::VectorXd& delta);

  int size() const { return n_; }
  int tailStart() const { return tail_start_; }
  int tailSize() const { return n_ - tail_start_; }
  /// Entry (i, j) of R with tail_start <= i <= j < size().
  double tail(int i, int j) const { return T_(i - tail_start_, j - tail_start_); }
  /// The dense tail block (tailSize() x tailSize(); storage may be larger).
  auto tailBlock() const { return T_.topLeftCorner(tailSize(), tailSize()); }
  /// Non-zeros of R: the head's plus the tail's upper triangle.
  long long nonZeros() const;
  /// Non-zeros of the tail's upper triangle right after the last factorize().
  long long tailNonZerosAtFactorization() const { return tail_nnz_at_factorization_; }

 private:
  void reserveTail(int t);
  /// Empties head and tail for an n-column factor with the given tail start.
  void startFactor(int n, int tail_start);
  using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  int n_ = 0;
  int tail_start_ = 0;
  Eigen::SparseMatrix<double, Eigen::RowMajor> head_;  ///< rows [0, tail_start) of R
  RowMajorMatrix T_;                                   ///< tail triangle (capacity >= tail size)
  Eigen::VectorXd d_;                                  ///< right-hand side, all n entries
  Eigen::VectorXd row_;                                ///< addRow's dense workspace
  std::vector<Eigen::Triplet<double>> head_entries_;   ///< the factorisations' head workspace
  long long tail_nnz_at_factorization_ = 0;
};

}  // namespace ocslam::batch
