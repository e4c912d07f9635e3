// SqrtInformation (QR or Cholesky factorisation, Givens updates of a square-root information
// factor) and the recursive covariance recovery against dense reference computations on
// random sparse problems.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <vector>

#include "ocslam/batch/covariance_recovery.h"
#include "ocslam/batch/normal_equations.h"
#include "ocslam/batch/sparse_sqrt_information.h"

namespace ocslam {
namespace {

struct Row {
  std::vector<int> cols;
  std::vector<double> vals;
  double rhs = 0.0;
};

// A random row over `width` consecutive columns ending at most at `n`.
Row randomRow(std::mt19937& rng, int lo, int n, int nonzeros) {
  std::uniform_int_distribution<int> col(lo, n - 1);
  std::normal_distribution<double> v(0.0, 1.0);
  Row r;
  for (int k = 0; k < nonzeros; ++k) {
    r.cols.push_back(col(rng));
    r.vals.push_back(v(rng));
  }
  r.rhs = v(rng);
  return r;
}

Eigen::MatrixXd dense(const std::vector<Row>& rows, int n, Eigen::VectorXd* b) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(static_cast<int>(rows.size()), n);
  b->resize(static_cast<int>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t k = 0; k < rows[i].cols.size(); ++k)
      A(static_cast<int>(i), rows[i].cols[k]) += rows[i].vals[k];
    (*b)(static_cast<int>(i)) = rows[i].rhs;
  }
  return A;
}

// Factorises a random problem (by QR of J, or by Cholesky of J^T J if `normal`), adds variables
// and rows by Givens rotations, and checks the solution and the tail's marginal.
void factorizeThenGivensRows(bool normal) {
  std::mt19937 rng(11);
  const int n0 = 30, tail_start = 18, extra = 6;
  std::vector<Row> rows;
  for (int i = 0; i < n0; ++i) {  // a diagonal for full rank, then random coupling
    rows.push_back({{i}, {2.0 + i % 3}, 0.1 * i});
    rows.push_back(randomRow(rng, 0, n0, 3));
  }
  Eigen::VectorXd b;
  const Eigen::MatrixXd A0 = dense(rows, n0, &b);
  batch::SqrtInformation R;
  ASSERT_TRUE(normal ? R.factorizeNormal(A0.sparseView(), b, tail_start)
                     : R.factorize(A0.sparseView(), b, tail_start));
  EXPECT_EQ(R.tailStart(), tail_start);
  // New variables at the end, then rows on the tail only (as the smoother adds them).
  R.addColumns(extra);
  const int n = n0 + extra;
  for (int i = 0; i < extra; ++i) rows.push_back({{n0 + i}, {1.5}, 0.2});
  for (int i = 0; i < 25; ++i) rows.push_back(randomRow(rng, tail_start, n, 3));
  for (std::size_t i = 2 * n0; i < rows.size(); ++i)
    R.addRow(rows[i].cols.data(), rows[i].vals.data(), static_cast<int>(rows[i].cols.size()),
             rows[i].rhs);
  const Eigen::MatrixXd A = dense(rows, n, &b);
  const Eigen::VectorXd x_ref = (A.transpose() * A).ldlt().solve(A.transpose() * b);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  R.solveTail(&x);
  EXPECT_LT((x.tail(n - tail_start) - x_ref.tail(n - tail_start)).cwiseAbs().maxCoeff(), 1e-10);
  R.solveAll(&x);
  EXPECT_LT((x - x_ref).cwiseAbs().maxCoeff(), 1e-10);
  // The marginal of the tail from the recursion against the dense inverse.
  const Eigen::MatrixXd Sigma = (A.transpose() * A).inverse();
  const Eigen::MatrixXd S = batch::recoverTrailingCovariance(R, tail_start);
  EXPECT_LT((S - Sigma.bottomRightCorner(n - tail_start, n - tail_start)).norm(),
            1e-10 * Sigma.norm());
  const Eigen::MatrixXd last = batch::recoverTrailingCovariance(R, n - 3);
  EXPECT_LT((last - Sigma.bottomRightCorner(3, 3)).norm(), 1e-10 * Sigma.norm());
}

TEST(SqrtInformation, FactorizeThenGivensRowsGiveTheLeastSquaresSolution) {
  factorizeThenGivensRows(false);
}

TEST(SqrtInformation, CholeskyOfTheNormalEquationsThenGivensRowsGiveTheSameSolution) {
  factorizeThenGivensRows(true);
}

TEST(SqrtInformation, RankDeficientJacobiansAreRefusedByBothFactorisations) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(5, 4);
  A.col(3) = A.col(1) + A.col(2);  // column 3 depends on 1 and 2
  batch::SqrtInformation R;
  EXPECT_FALSE(R.factorize(A.sparseView(), Eigen::VectorXd::Ones(5), 2));
  EXPECT_EQ(R.size(), 0);
  EXPECT_FALSE(R.factorizeNormal(A.sparseView(), Eigen::VectorXd::Ones(5), 2));
  EXPECT_EQ(R.size(), 0);
}

TEST(SqrtInformation, GivensOnAnEmptyFactorIsAQrOfTheRows) {
  std::mt19937 rng(5);
  const int n = 12;
  batch::SqrtInformation R;
  R.addColumns(n);
  std::vector<Row> rows;
  for (int i = 0; i < n; ++i) rows.push_back({{i}, {1.0 + 0.1 * i}, 1.0});
  for (int i = 0; i < 40; ++i) rows.push_back(randomRow(rng, 0, n, 4));
  for (const Row& r : rows)
    R.addRow(r.cols.data(), r.vals.data(), static_cast<int>(r.cols.size()), r.rhs);
  Eigen::VectorXd b;
  const Eigen::MatrixXd A = dense(rows, n, &b);
  const Eigen::MatrixXd T = R.trailingFactor(0);
  const Eigen::MatrixXd RtR = T.transpose() * T;  // R^T R = A^T A
  EXPECT_LT((RtR - A.transpose() * A).norm(), 1e-10 * (A.transpose() * A).norm());
  EXPECT_EQ(R.nonZeros(), n * (n + 1) / 2);
  Eigen::VectorXd x;
  R.solveAll(&x);
  EXPECT_LT((x - A.colPivHouseholderQr().solve(b)).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(SqrtInformation, RowsOutsideTheTailAreRefused) {
  batch::SqrtInformation R;
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(4, 4);
  ASSERT_TRUE(R.factorize(A.sparseView(), Eigen::VectorXd::Ones(4), 2));
  const int col = 1;
  const double val = 1.0;
  EXPECT_THROW(R.addRow(&col, &val, 1, 0.0), std::logic_error);
}

TEST(SqrtInformation, SolveNormalAndSetSolutionAgreeWithTheDenseNormalEquations) {
  // solveNormal: (R^T R)^-1 g for a new gradient g (the chord iterations); setSolution(x):
  // d = R x, so that back substitution returns x.
  std::mt19937 rng(5);
  const int n = 24, tail_start = 15;
  std::vector<Row> rows;
  for (int i = 0; i < n; ++i) {
    rows.push_back({{i}, {1.0 + i % 4}, 0.3});
    rows.push_back(randomRow(rng, 0, n, 4));
  }
  Eigen::VectorXd b;
  const Eigen::MatrixXd A = dense(rows, n, &b);
  batch::SqrtInformation R;
  ASSERT_TRUE(R.factorize(A.sparseView(), b, tail_start));
  const Eigen::VectorXd g = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
  Eigen::VectorXd x;
  R.solveNormal(g, &x);
  const Eigen::VectorXd x_ref = (A.transpose() * A).ldlt().solve(g);
  EXPECT_LT((x - x_ref).cwiseAbs().maxCoeff(), 1e-10 * x_ref.cwiseAbs().maxCoeff());
  R.setSolution(x_ref);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(n);
  R.solveAll(&y);
  EXPECT_LT((y - x_ref).cwiseAbs().maxCoeff(), 1e-10 * x_ref.cwiseAbs().maxCoeff());
}

// The smoother's use of the tail: a factor whose tail is one chain group (the newest pose) and
// the block (landmarks); then poses enter as chain groups before the block, with odometry rows
// on the last group and the new one and measurement rows on the last group and a landmark,
// and landmarks enter at the block's end. Checked against the dense least-squares solution
// and marginals, for the QR and the Cholesky factorisations.
void chainThenBlock(bool normal) {
  std::mt19937 rng(17);
  std::normal_distribution<double> v(0.0, 1.0);
  // Columns 0-8: three older poses (head), 9-11: the newest pose (chain), 12-19: 4 landmarks.
  const int n0 = 20, tail_start = 9, chain = 3;
  std::vector<Row> rows;
  for (int i = 0; i < n0; ++i) rows.push_back({{i}, {1.0 + 0.25 * (i % 5)}, 0.1 * i});
  auto randomOn = [&](std::vector<int> cols) {
    Row r;
    for (int c : cols) {
      r.cols.push_back(c);
      r.vals.push_back(v(rng));
    }
    r.rhs = v(rng);
    return r;
  };
  for (int k = 0; k < 3; ++k)  // odometry between the poses 0-3
    for (int i = 0; i < 3; ++i) rows.push_back(randomOn({3 * k, 3 * k + 1, 3 * k + 2, 3 * k + 3}));
  for (int l = 0; l < 4; ++l)  // every pose sees landmarks l and l + 1 (mod 4)
    for (int k = 0; k < 4; ++k)
      rows.push_back(randomOn({3 * k, 3 * k + 2, 12 + 2 * ((l + k) % 4), 13 + 2 * ((l + k) % 4)}));
  Eigen::VectorXd b;
  const Eigen::MatrixXd A0 = dense(rows, n0, &b);
  batch::SqrtInformation R;
  ASSERT_TRUE(normal ? R.factorizeNormal(A0.sparseView(), b, tail_start, chain)
                     : R.factorize(A0.sparseView(), b, tail_start, chain));
  ASSERT_EQ(R.chainGroups(), 1);
  ASSERT_EQ(R.blockSize(), 8);
  int newest = tail_start, n = n0;
  std::vector<int> landmarks = {12, 14, 16, 18};
  for (int step = 0; step < 6; ++step) {
    const int pose = R.addColumns(3, batch::SqrtInformation::Part::kChain);
    ASSERT_EQ(pose, n);
    n += 3;
    for (int i = 0; i < 3; ++i) {
      Row r = randomOn({newest, newest + 1, newest + 2, pose, pose + 1, pose + 2});
      r.vals[3 + i] += 3.0;  // a well-conditioned odometry block on the new pose
      rows.push_back(r);
      R.addRow(r.cols.data(), r.vals.data(), static_cast<int>(r.cols.size()), r.rhs);
    }
    newest = pose;
    if (step % 2 == 1) {  // a new landmark, initialised by two rows on it
      const int l = R.addColumns(2, batch::SqrtInformation::Part::kBlock);
      n += 2;
      landmarks.push_back(l);
      for (int i = 0; i < 2; ++i) {
        Row r = randomOn({newest, newest + 1, newest + 2, l, l + 1});
        r.vals[3 + i] += 2.0;
        rows.push_back(r);
        R.addRow(r.cols.data(), r.vals.data(), static_cast<int>(r.cols.size()), r.rhs);
      }
    }
    for (int m = 0; m < 2; ++m) {  // measurements of two existing landmarks
      const int l = landmarks[(step + 3 * m) % landmarks.size()];
      for (int i = 0; i < 2; ++i) {
        Row r = randomOn({newest, newest + 1, newest + 2, l, l + 1});
        rows.push_back(r);
        R.addRow(r.cols.data(), r.vals.data(), static_cast<int>(r.cols.size()), r.rhs);
      }
    }
  }
  ASSERT_EQ(R.size(), n);
  EXPECT_EQ(R.chainGroups(), 7);
  const Eigen::MatrixXd A = dense(rows, n, &b);
  const Eigen::MatrixXd H = A.transpose() * A;
  const Eigen::VectorXd x_ref = H.ldlt().solve(A.transpose() * b);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  R.solveAll(&x);
  EXPECT_LT((x - x_ref).cwiseAbs().maxCoeff(), 1e-9);
  Eigen::VectorXd t = Eigen::VectorXd::Zero(n);
  R.solveTail(&t);
  EXPECT_LT((t.tail(n - tail_start) - x_ref.tail(n - tail_start)).cwiseAbs().maxCoeff(), 1e-9);
  // The newest pose alone from its rows and the block's solution.
  Eigen::VectorXd y = x_ref;
  y.segment<3>(newest).setZero();
  R.solveNewestGroup(&y);
  EXPECT_LT((y.segment<3>(newest) - x_ref.segment<3>(newest)).cwiseAbs().maxCoeff(), 1e-9);
  // The joint marginal of [newest pose; landmarks], R's trailing rows, in their order.
  const Eigen::MatrixXd Sigma = H.inverse();
  std::vector<int> cols;
  const Eigen::MatrixXd S = batch::recoverTrailingCovariance(R, newest, &cols);
  ASSERT_EQ(cols.size(), 3u + 2u * landmarks.size());
  for (int c = 0; c < 3; ++c) EXPECT_EQ(cols[c], newest + c);
  for (std::size_t i = 0; i < cols.size(); ++i)
    for (std::size_t j = 0; j < cols.size(); ++j)
      EXPECT_NEAR(S(i, j), Sigma(cols[i], cols[j]), 1e-9 * Sigma.norm()) << i << " " << j;
  // R^T R = H over the whole tail, chain groups included.
  const Eigen::MatrixXd T = R.trailingFactor(tail_start, &cols);
  ASSERT_EQ(static_cast<int>(cols.size()), n - tail_start);
  Eigen::MatrixXd H_tail_schur = Sigma(cols, cols).inverse();  // the tail's marginal information
  EXPECT_LT((T.transpose() * T - H_tail_schur).norm(), 1e-8 * H_tail_schur.norm());
  // solveNormal and setSolution over the chain and the block.
  const Eigen::VectorXd grad = Eigen::VectorXd::LinSpaced(n, -1.0, 1.0);
  Eigen::VectorXd z;
  R.solveNormal(grad, &z);
  const Eigen::VectorXd z_ref = H.ldlt().solve(grad);
  EXPECT_LT((z - z_ref).cwiseAbs().maxCoeff(), 1e-9 * z_ref.cwiseAbs().maxCoeff());
  R.setSolution(z_ref);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(n);
  R.solveAll(&w);
  EXPECT_LT((w - z_ref).cwiseAbs().maxCoeff(), 1e-9 * z_ref.cwiseAbs().maxCoeff());
  // A row on two chain groups that are not adjacent, or on the head, is refused; the first
  // column of a trailing factor must start a group.
  const int far[2] = {tail_start, newest};
  const double vals[2] = {1.0, 1.0};
  EXPECT_THROW(R.addRow(far, vals, 2, 0.0), std::logic_error);
  const int head = 0;
  EXPECT_THROW(R.addRow(&head, vals, 1, 0.0), std::logic_error);
  EXPECT_THROW(R.trailingFactor(newest + 1), std::logic_error);
}

TEST(SqrtInformation, PosesEnterAsChainGroupsBeforeTheLandmarkBlock) { chainThenBlock(false); }

TEST(SqrtInformation, ChainGroupsAfterACholeskyFactorGiveTheSameSolution) { chainThenBlock(true); }

TEST(SqrtInformation, ARowOnTheNewestPoseCostsTheSameWhateverTheChainLength) {
  // A measurement row on the newest pose and a landmark meets only the newest group's rows and
  // the block: the chain rows of older poses keep their entries (none of them changes).
  batch::SqrtInformation R;
  R.addColumns(3, batch::SqrtInformation::Part::kChain);
  const int l = R.addColumns(2, batch::SqrtInformation::Part::kBlock);
  std::vector<int> poses = {0};
  for (int c = 0; c < 5; ++c) {
    const double one = 1.0;
    R.addRow(&c, &one, 1, 0.0);  // priors on the first pose and the landmark
  }
  for (int k = 0; k < 40; ++k) {
    const int p = R.addColumns(3, batch::SqrtInformation::Part::kChain);
    for (int i = 0; i < 3; ++i) {
      const int cols[2] = {poses.back() + i, p + i};
      const double vals[2] = {-1.0, 1.0};
      R.addRow(cols, vals, 2, 0.1);
    }
    poses.push_back(p);
    const int cols[3] = {p, l, l + 1};
    const double vals[3] = {0.5, 1.0, -0.3};
    R.addRow(cols, vals, 3, 0.2);
  }
  const Eigen::MatrixXd before = R.trailingFactor(0);
  const int cols[3] = {poses.back(), l, l + 1};
  const double vals[3] = {0.7, 0.2, 1.0};
  R.addRow(cols, vals, 3, -0.1);
  const Eigen::MatrixXd after = R.trailingFactor(0);
  const int older = 3 * (static_cast<int>(poses.size()) - 1);  // rows of every older pose
  EXPECT_EQ((after.topRows(older) - before.topRows(older)).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT((after.bottomRows(5) - before.bottomRows(5)).cwiseAbs().maxCoeff(), 0.0);
  // Structural non-zeros: 3 rows per pose over its group, the next and the block.
  EXPECT_EQ(R.tailNonZeros(), R.nonZeros());
  EXPECT_LT(R.tailNonZeros(), 41LL * 3 * (6 + 2) + 3);
}

TEST(NormalEquations, AssembledBlocksFactorAndSolveAsTheDenseNormalEquations) {
  // Blocks of sizes 3, 2, 3, 2, 3 in column order; factors on one or two blocks (one on a
  // constant variable, -1, whose Jacobian must be ignored), random whitened Jacobians.
  std::mt19937 rng(7);
  std::normal_distribution<double> v(0.0, 1.0);
  const std::vector<int> dim = {3, 2, 3, 2, 3};
  std::vector<int> col(dim.size(), 0);
  for (std::size_t k = 1; k < dim.size(); ++k) col[k] = col[k - 1] + dim[k - 1];
  const int n = col.back() + dim.back();
  const std::vector<std::pair<int, int>> factors = {{0, -1}, {0, 2}, {2, 1}, {2, 4}, {4, 3},
                                                    {-1, 1}, {3, 0}, {1, 3}, {4, -1}};
  batch::NormalEquations ne;
  ASSERT_TRUE(ne.setPattern(col, dim, factors));
  ne.clear();
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3 * static_cast<int>(factors.size()), n);
  Eigen::VectorXd bb = Eigen::VectorXd::Zero(J.rows());
  for (std::size_t f = 0; f < factors.size(); ++f) {
    const int rows = 3;
    const auto [a, c] = factors[f];
    const int da = a < 0 ? 3 : dim[a], dc = c < 0 ? 3 : dim[c];
    std::vector<double> Ja(rows * da), Jc(rows * dc), b(rows);
    for (double& x : Ja) x = v(rng);
    for (double& x : Jc) x = v(rng);
    for (double& x : b) x = v(rng);
    for (int i = 0; i < rows; ++i) {
      const int r = 3 * static_cast<int>(f) + i;
      bb(r) = b[i];
      for (int k = 0; a >= 0 && k < da; ++k) J(r, col[a] + k) = Ja[i * da + k];
      for (int k = 0; c >= 0 && k < dc; ++k) J(r, col[c] + k) = Jc[i * dc + k];
    }
    ne.addFactor(static_cast<int>(f), rows, Ja.data(), Jc.data(), b.data());
  }
  const Eigen::MatrixXd H = J.transpose() * J;
  const Eigen::VectorXd g = J.transpose() * bb;
  EXPECT_LT((ne.gradient() - g).cwiseAbs().maxCoeff(), 1e-12 * g.cwiseAbs().maxCoeff());
  ASSERT_TRUE(ne.factorize());
  Eigen::VectorXd x;
  ne.solve(&x);
  const Eigen::VectorXd x_ref = H.ldlt().solve(g);
  EXPECT_LT((x - x_ref).cwiseAbs().maxCoeff(), 1e-10 * x_ref.cwiseAbs().maxCoeff());
  // The exported R: R^T R = H, its solution H^-1 g, and its tail's marginal the inverse's.
  batch::SqrtInformation R;
  const int tail_start = col[3];
  ASSERT_TRUE(ne.exportFactor(tail_start, 0, &R));
  Eigen::VectorXd y = Eigen::VectorXd::Zero(n);
  R.solveAll(&y);
  EXPECT_LT((y - x_ref).cwiseAbs().maxCoeff(), 1e-10 * x_ref.cwiseAbs().maxCoeff());
  const Eigen::MatrixXd Sigma = H.inverse();
  const Eigen::MatrixXd S = batch::recoverTrailingCovariance(R, tail_start);
  EXPECT_LT((S - Sigma.bottomRightCorner(n - tail_start, n - tail_start)).norm(),
            1e-10 * Sigma.norm());
  // A gradient-only assembly changes g, not the factor: the same solve of the new g.
  ne.clear(true);
  std::vector<double> Ja(9, 1.0), Jc(9, 0.5), b = {1.0, -2.0, 0.5};
  ne.addFactor(1, 3, Ja.data(), Jc.data(), b.data(), true);
  Eigen::VectorXd g2 = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < 3; ++k) {
    g2(col[0] + k) = 1.0 * (b[0] + b[1] + b[2]);
    g2(col[2] + k) = 0.5 * (b[0] + b[1] + b[2]);
  }
  EXPECT_LT((ne.gradient() - g2).cwiseAbs().maxCoeff(), 1e-14);
  ne.solve(&x);
  EXPECT_LT((x - H.ldlt().solve(g2)).cwiseAbs().maxCoeff(), 1e-10);
}

}  // namespace
}  // namespace ocslam
