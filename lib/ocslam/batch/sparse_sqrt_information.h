#pragma once
// SqrtInformation: the square-root information factor R (upper triangular, R^T R = J^T J) and
// its right-hand side d of a linearised least-squares problem J delta = b, kept in the form the
// incremental smoother needs (docs/estimators.md, "Incremental smoothing (isam-like)").
//
// Every column has a fixed id (its index in delta and d: the batch step's column order, then
// the order in which columns were added). R's elimination order is
//
//   head   ids [0, tail_start): the rows no row added since the last factorisation can reach
//          (sparse rows, frozen until the next one);
//   chain  groups of columns (the poses since the last factorisation, in order): each group's
//          rows have entries in their own group, the next group and the block only;
//   block  the columns ordered last (the landmarks), a dense upper triangle; a new block column
//          enters at the block's end.
//
// A new chain group enters after the last group, before the block: its columns are zero in
// every existing row, so R stays triangular. Rows added incrementally may touch only tail
// columns, their chain columns within two consecutive groups (odometry: the newest pose and
// the next; a measurement: the newest pose and a landmark). They are eliminated by Givens
// rotations (iSAM, Kaess et al. T-RO 2008, Section III) from their first group on: a row that
// starts at the newest group meets only that group's rows and the block, so it costs
// O(|block|^2) whatever the number of poses since the last factorisation. Because no new row
// reaches the head, the tail's solution is exact by back substitution over the tail alone.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

namespace ocslam::batch {

class SqrtInformation {
 public:
  /// Where new columns enter the elimination order (addColumns).
  enum class Part {
    kChain,  ///< a new chain group after the last one (at most 3 columns: a pose)
    kBlock,  ///< at the end of the block (a landmark)
  };

  /// Factorises J (m x n, columns already in elimination order) by sparse QR, J = Q R, with
  /// d = Q^T b. Columns >= tail_start form the tail: its first `chain_columns` (0 to 3) one
  /// chain group, the rest the block. Ids are J's column indices. Returns false if J has not
  /// full column rank (R is then left empty).
  bool factorize(const Eigen::SparseMatrix<double>& J, const Eigen::VectorXd& b, int tail_start,
                 int chain_columns = 0);
  /// The same R and d from the normal equations: the Cholesky factor L L^T = J^T J (CHOLMOD,
  /// simplicial, the caller's order kept), R = L^T, d = L^-1 J^T b. Squares J's condition
  /// number, so only for a well-conditioned J (no stiff direction). Returns false if J^T J is
  /// not positive definite (R is then left empty).
  bool factorizeNormal(const Eigen::SparseMatrix<double>& J, const Eigen::VectorXd& b,
                       int tail_start, int chain_columns = 0);

  /// Loads R = L^T and d from the lower-triangular Cholesky factor L L^T = J^T J in compressed
  /// columns, the diagonal first in each (CHOLMOD's simplicial packed layout), and
  /// d = L^-1 J^T b computed here from g = J^T b; the tail as in factorize(). Returns false (R
  /// left empty) if a diagonal entry is not positive or d is not finite.
  bool setFromCholesky(int n, int tail_start, int chain_columns, const long* Lp, const long* Li,
                       const double* Lx, const Eigen::VectorXd& g);

  /// Empties the factor and makes every later column part of the tail (tail_start = 0).
  void clear();

  /// Adds `count` columns with the next ids, as a new chain group or at the block's end (zero
  /// rows until a row reaches them). Returns the first new id.
  int addColumns(int count, Part part = Part::kBlock);

  /// Eliminates the row  sum_k value_k delta_{col_k} = rhs  (col_k: ids, repeats summed) into
  /// the tail by Givens rotations. Every column must be in the tail, and its chain columns in
  /// one group or two consecutive ones (std::logic_error otherwise). A rotation that would meet
  /// an empty diagonal places the remaining row there instead.
  void addRow(const int* cols, const double* values, int count, double rhs);

  /// Back substitution over the tail: delta[c] for every tail id c (delta has size()).
  void solveTail(Eigen::VectorXd* delta) const;
  /// Back substitution of the last chain group only, with the block's solution taken from
  /// `delta` as it stands (the newest pose after a propagation: the block rows are not changed
  /// by the odometry row, so their solution is the one already known).
  void solveNewestGroup(Eigen::VectorXd* delta) const;
  /// Back substitution of the rows from column `first` to the end of the elimination order
  /// (`first` as for trailingFactor: a chain group's first column or a block column); the rest
  /// of `delta` is left as it is. From the newest pose's group: the newest pose and the block,
  /// what iSAM 1.6's estimator reports at every step (batch/isam16.h).
  void solveTrailing(int first, Eigen::VectorXd* delta) const;
  /// Back substitution over the whole factor (head rows use the tail's solution).
  void solveAll(Eigen::VectorXd* delta) const;
  /// x = (R^T R)^-1 g: forward substitution with R^T, then back substitution with R (x sized to
  /// size()). The chord iterations of a batch step: a new gradient, this factor.
  void solveNormal(const Eigen::VectorXd& g, Eigen::VectorXd* x) const;
  /// Sets d = R delta, so that R's solution is `delta`: R keeps its linearisation (information)
  /// while the estimate it stands for moves to lin [+] delta.
  void setSolution(const Eigen::VectorXd& delta);

  /// The rows and columns of R from column `first` to the end of the elimination order, as a
  /// dense upper triangle in that order, and (if `columns`) the id of each of its columns.
  /// `first` must be the first column of a chain group or a block column (std::logic_error
  /// otherwise). Their joint marginal is (T^T T)^-1 (batch/covariance_recovery.h).
  Eigen::MatrixXd trailingFactor(int first, std::vector<int>* columns = nullptr) const;

  int size() const { return n_; }
  int tailStart() const { return tail_start_; }
  int tailSize() const { return n_ - tail_start_; }
  int chainGroups() const { return static_cast<int>(groups_.size()); }
  int blockSize() const { return nb_; }
  /// Structural non-zeros of R: the head's, the chain rows' and the block's upper triangle.
  long long nonZeros() const;
  /// Structural non-zeros of the tail (chain rows and block).
  long long tailNonZeros() const;
  /// tailNonZeros() right after the last factorisation.
  long long tailNonZerosAtFactorization() const { return tail_nnz_at_factorization_; }

 private:
  static constexpr int kWindow = 6;  ///< a chain row's entries in its group and the next
  struct Group {
    int first = 0;  ///< first chain position
    int dim = 0;
  };
  using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  /// Empties head and tail for an n-column factor with the given tail and its chain group.
  void startFactor(int n, int tail_start, int chain_columns);
  void reserveChain(int rows);
  void reserveBlock(int cols);
  void growD(int n);
  /// R x = rhs by back substitution over the tail (by id), then the head if `all`.
  void backSubstitute(const double* rhs, double* x, bool all) const;
  /// The same over the block's positions from q0 and the chain's from p0 only (the rows from a
  /// trailing column on: solveTrailing; 0, 0 for the whole tail).
  void backSubstituteTrailing(int p0, int q0, const double* rhs, double* x) const;
  /// x of chain row p's column from rhs, the later chain columns' x and the block's solution
  /// by position in xb_.
  void solveChainRow(int p, const double* rhs, double* x) const;
  /// Entry (i, j) of R's tail (ids, i <= j) in the layout a factorisation leaves: one chain
  /// group of nc_ columns, then the block.
  void setFactorTailEntry(int i, int j, double value);
  /// The chain row at position p: its group, its window (entries for chain positions
  /// groups_[g].first + k) and its block entries.
  int groupOf(int p) const { return chain_group_[p]; }
  double* window(int p) { return chain_win_.data() + static_cast<Eigen::Index>(p) * kWindow; }
  const double* window(int p) const {
    return chain_win_.data() + static_cast<Eigen::Index>(p) * kWindow;
  }
  double* chainBlock(int p) { return chain_block_.data() + p * chain_block_.cols(); }
  const double* chainBlock(int p) const { return chain_block_.data() + p * chain_block_.cols(); }
  double* blockRow(int q) { return block_.data() + q * block_.cols(); }
  const double* blockRow(int q) const { return block_.data() + q * block_.cols(); }
  /// Window width of the rows of group g (its own columns and the next group's).
  int windowWidth(int g) const;

  int n_ = 0;
  int tail_start_ = 0;
  Eigen::SparseMatrix<double, Eigen::RowMajor> head_;  ///< rows [0, tail_start) of R, by id
  Eigen::VectorXd d_;                                  ///< right-hand side, by id
  /// Tail column id -> position: >= 0 a block position, < 0 chain position -(value + 1).
  std::vector<int> where_;
  // The chain: nc_ positions in groups; per position its id, group, window and block entries.
  std::vector<Group> groups_;
  int nc_ = 0;
  std::vector<int> chain_id_, chain_group_;
  RowMajorMatrix chain_win_;    ///< capacity x kWindow
  RowMajorMatrix chain_block_;  ///< capacity x block capacity
  // The block: nb_ positions, ids and the dense upper triangle.
  int nb_ = 0;
  std::vector<int> block_id_;
  RowMajorMatrix block_;  ///< block capacity x block capacity
  // Workspaces.
  mutable Eigen::VectorXd xb_;  ///< the block's solution, by position
  Eigen::VectorXd wb_;          ///< addRow: the row's block part
  std::vector<Eigen::Triplet<double>> head_entries_;
  long long tail_nnz_at_factorization_ = 0;
};

}  // namespace ocslam::batch
