#include "ocslam/batch/isam_gauss_newton.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "ocslam/batch/isam_ceres_fallback.h"
#include "ocslam/batch/isam_stop_rules.h"

namespace ocslam::batch {

namespace {

/// Each backtracking halving shortens the step by this factor (backtracking_halvings).
constexpr double kBacktrackFactor = 0.5;

}  // namespace

IsamGaussNewton::IsamGaussNewton(IsamGraph* graph, const IsamLikeOptions& options,
                                 IsamLikeCounters* counters)
    : g_(*graph), options_(options), counters_(*counters) {}

void IsamGaussNewton::prepare() {
  // 1. The ordering: older poses, the newest pose, the landmarks (batch/isam_ordering.h).
  ordering_ = reorder(&g_);
  rows_ = 0;
  for (const auto& f : g_.factors) rows_ += f.rows;
  // 2. The normal equations' pattern and CHOLMOD's analysis, once for this ordering.
  cholesky_ = useCholesky();
  setPattern();
  b_.resize(rows_);
  J_.resize(rows_, ordering_.columns);
  g_.stiff_sigma = options_.lateral_sigma;
}

IsamSolveOutcome IsamGaussNewton::singleStep() {
  prepare();
  // One factorisation at the current estimate (lin := estimate, delta := the step), kept as R.
  double cost = 0.0;
  if (!factorAndSolve(&cost) || !keepFactor()) return IsamSolveOutcome::kFailed;
  ++counters_.gauss_newton_iterations;
  g_.applyDeltaAll();
  return IsamSolveOutcome::kConverged;
}

IsamSolveOutcome IsamGaussNewton::solve() {
  prepare();
  // 3. Gauss-Newton from the current estimate.
  const std::vector<double> before = g_.storage;
  if (iterate()) {
    g_.applyDeltaAll();
    return IsamSolveOutcome::kConverged;
  }
  // 4. Gauss-Newton failed (the cost rose, or it ran out of iterations): Levenberg-Marquardt by
  // Ceres from the estimate before it, with the lateral-sigma continuation of the batch MAP.
  g_.storage = before;
  ++counters_.ceres_fallbacks;
  const bool converged = solveByCeres(&g_, options_);
  // 5. R at Ceres' solution (one linearisation).
  double cost = 0.0;
  bool kept = factorAndSolve(&cost);
  if (kept) {
    g_.delta.setZero(ordering_.columns);  // Ceres' optimum is the linearisation point
    kept = keepFactor();
  }
  if (!kept) return IsamSolveOutcome::kFailed;
  return converged ? IsamSolveOutcome::kConverged : IsamSolveOutcome::kUnconverged;
}

void IsamGaussNewton::setPattern() {
  std::vector<int> block_col, block_dim, block_at(g_.vars.size(), -1);
  for (std::size_t k = 0; k < ordering_.blocks.size(); ++k) {
    const int v = ordering_.blocks[k];
    block_at[v] = static_cast<int>(k);
    block_col.push_back(g_.vars[v].col);
    block_dim.push_back(g_.vars[v].dim);
  }
  std::vector<std::pair<int, int>> factor_blocks(g_.factors.size());
  for (std::size_t f = 0; f < g_.factors.size(); ++f) {
    const auto& fa = g_.factors[f];
    factor_blocks[f] = {block_at[fa.vars[0]], fa.nvars > 1 ? block_at[fa.vars[1]] : -1};
  }
  if (!g_.normal.setPattern(block_col, block_dim, factor_blocks, cholesky_)) cholesky_ = false;
}

bool IsamGaussNewton::iterate() {
  GaussNewtonStopRules rules(stopRuleOptions(options_));
  bool factorized = false;
  std::vector<double> prev_storage, step_storage;  // the estimate before and after the last step
  for (int it = 0; it < options_.gauss_newton_iterations + 1; ++it) {
    // 1. Relinearise every factor at the current estimate. While the steps are large, factorise
    // anew (Gauss-Newton); once the last step was at most relinearize_step, the factor of the
    // last linearisation serves for the step (a chord iteration: the new gradient, the last
    // factor), so the iteration still converges to J^T r = 0, the batch MAP of the prefix.
    double cost = 0.0;
    const bool chord = factorized && rules.lastStep() <= options_.relinearize_step;
    if (chord) {
      if (!linearize(&cost, false)) return false;
      if (cholesky_) {
        g_.normal.solve(&step_);
      } else {
        g_.R.solveNormal(g_.normal.gradient(), &step_);
      }
      if (!step_.allFinite()) return false;
      ++counters_.chord_iterations;
    } else {
      if (!factorAndSolve(&cost)) return false;
      factorized = true;
    }
    // 2. Diverging: the cost rose by more than rounding. The last step is then halved until
    // the cost falls (a step too long for the linearisation, e.g. after a long drift), and the
    // iteration restarts there with a new factorisation.
    if (!rules.accepts(cost)) {
      if (!backtrack(rules, prev_storage, step_storage, &cost)) return false;
      ++counters_.backtracks;
      rules.restart(cost);
      continue;
    }
    // 3. The step's size and the stop rules (batch/isam_stop_rules.h).
    ++counters_.gauss_newton_iterations;
    const double step_norm =
        chord ? step_.lpNorm<Eigen::Infinity>() : g_.delta.lpNorm<Eigen::Infinity>();
    if (chord) g_.delta += step_;
    const StopVerdict verdict = rules.accept(cost, step_norm);
    if (verdict.at_floor) ++counters_.floor_stops;
    if (verdict.stop()) return keepFactor();
    // 4. The step: every variable at lin [+] delta.
    if (it == options_.gauss_newton_iterations) return false;
    prev_storage = g_.storage;
    g_.applyDeltaAll();
    step_storage = g_.storage;
  }
  return false;
}

bool IsamGaussNewton::backtrack(const GaussNewtonStopRules& rules, const std::vector<double>& from,
                                const std::vector<double>& to, double* cost) {
  double alpha = 1.0;
  for (int h = 0; h < options_.backtracking_halvings; ++h) {
    alpha *= kBacktrackFactor;
    g_.interpolate(from, to, alpha);
    *cost = g_.cost();
    if (rules.accepts(*cost)) return true;
  }
  return false;
}

bool IsamGaussNewton::linearize(double* cost, bool factor) {
  const bool qr = factor && !cholesky_;
  g_.normal.clear(!factor || qr);
  if (qr) triplets_.clear();
  *cost = 0.0;
  bool finite = true;
  int row = 0;
  for (std::size_t f = 0; f < g_.factors.size(); ++f) {
    const auto& fa = g_.factors[f];
    finite = g_.linearize(fa, &l_) && finite;
    double rhs[3];
    for (int i = 0; i < fa.rows; ++i) {
      rhs[i] = -l_.r[i];
      *cost += 0.5 * l_.r[i] * l_.r[i];
    }
    g_.normal.addFactor(static_cast<int>(f), fa.rows, l_.J[0].data(), l_.J[1].data(), rhs,
                        !factor || qr);
    if (qr) {
      for (int i = 0; i < fa.rows; ++i) {
        b_(row + i) = rhs[i];
        for (int k = 0; k < fa.nvars; ++k) {
          const IsamGraph::Var& var = g_.vars[fa.vars[k]];
          if (var.col < 0) continue;
          for (int c = 0; c < var.dim; ++c)
            triplets_.emplace_back(row + i, var.col + c, l_.J[k][i * var.dim + c]);
        }
      }
      row += fa.rows;
    }
  }
  return finite;
}

bool IsamGaussNewton::factorAndSolve(double* cost) {
  std::copy(g_.storage.begin(), g_.storage.end(), g_.lin.begin());
  if (!linearize(cost, true)) return false;
  if (cholesky_) {
    ++counters_.cholesky_factorizations;
    if (g_.normal.factorize()) {
      g_.normal.solve(&g_.delta);
      return g_.delta.allFinite();
    }
    // Not positive definite in floating point (a stiff direction squared past rounding):
    // this batch step continues with the QR of J.
    --counters_.cholesky_factorizations;
    cholesky_ = false;
    if (!linearize(cost, true)) return false;
  }
  J_.setFromTriplets(triplets_.begin(), triplets_.end());
  if (!g_.R.factorize(J_, b_, ordering_.tail_start, ordering_.chain_columns)) return false;
  g_.delta.setZero(ordering_.columns);
  g_.R.solveAll(&g_.delta);
  return g_.delta.allFinite();
}

bool IsamGaussNewton::keepFactor() {
  if (cholesky_ && keepQrFactor()) {
    // One QR of J at the last factorisation's point, lin (the same R^T R as the Cholesky's,
    // without its squared condition number): R's solution is still lin [+] delta.
    const std::vector<double> estimate = g_.storage;
    std::copy(g_.lin.begin(), g_.lin.end(), g_.storage.begin());
    cholesky_ = false;
    double unused = 0.0;
    const bool ok = linearize(&unused, true);
    g_.storage = estimate;
    if (!ok) return false;
    J_.setFromTriplets(triplets_.begin(), triplets_.end());
    if (!g_.R.factorize(J_, b_, ordering_.tail_start, ordering_.chain_columns)) return false;
  } else if (cholesky_ &&
             !g_.normal.exportFactor(ordering_.tail_start, ordering_.chain_columns, &g_.R)) {
    return false;
  }
  g_.R.setSolution(g_.delta);
  return true;
}

bool IsamGaussNewton::useCholesky() const {
  switch (options_.factorization) {
    case IsamFactorization::kQr:
      return false;
    case IsamFactorization::kCholesky:
    case IsamFactorization::kCholeskyThenQr:
      // Even with the stiff lateral sigma (docs/estimators.md): the estimate still converges
      // to the batch MAP; the factor's rounding (eps cond(J)^2) reaches the marginals unless
      // the kept factor is a QR (kCholeskyThenQr).
      return true;
    case IsamFactorization::kAuto:
    default:
      // The stiff lateral sigma (1e-6 m) makes J^T J's condition number ~1e20: QR of J then.
      // With no stiff direction J^T J is well conditioned and its Cholesky much cheaper.
      return !g_.any_degenerate;
  }
}

bool IsamGaussNewton::keepQrFactor() const {
  return options_.factorization == IsamFactorization::kCholeskyThenQr && g_.any_degenerate;
}

}  // namespace ocslam::batch
