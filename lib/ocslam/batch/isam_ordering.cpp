#include "ocslam/batch/isam_ordering.h"

#include <ccolamd.h>

#include <algorithm>
#include <stdexcept>

namespace ocslam::batch {

namespace {

// The constraint sets of CCOLAMD (cmember): ordered in this order, each by fill within it.
constexpr int kOlderPoses = 0;
constexpr int kNewestPose = 1;
constexpr int kLandmarks = 2;

}  // namespace

IsamOrdering reorder(IsamGraph* graph) {
  IsamGraph& g = *graph;
  // 1. The free variables (those with columns) as blocks, in variable order.
  std::vector<int> free_vars;
  std::vector<int> block_of(g.vars.size(), -1);
  for (std::size_t v = 0; v < g.vars.size(); ++v)
    if (g.vars[v].col >= 0) {
      block_of[v] = static_cast<int>(free_vars.size());
      free_vars.push_back(static_cast<int>(v));
    }
  const int nblocks = static_cast<int>(free_vars.size());
  const int nrows = static_cast<int>(g.factors.size());
  // 2. The factor-by-block pattern in compressed columns (one row per factor).
  std::vector<int> count(nblocks + 1, 0);
  for (const auto& f : g.factors)
    for (int k = 0; k < f.nvars; ++k)
      if (block_of[f.vars[k]] >= 0) ++count[block_of[f.vars[k]] + 1];
  std::vector<int> p(nblocks + 1, 0);
  for (int c = 0; c < nblocks; ++c) p[c + 1] = p[c] + count[c + 1];
  const int nnz = p[nblocks];
  const std::size_t alen = ccolamd_recommended(nnz, nrows, nblocks);
  std::vector<int> A(std::max<std::size_t>(alen, 1), 0);
  {
    std::vector<int> fillp(p.begin(), p.end() - 1);
    for (int r = 0; r < nrows; ++r) {
      const auto& f = g.factors[r];
      for (int k = 0; k < f.nvars; ++k)
        if (block_of[f.vars[k]] >= 0) A[fillp[block_of[f.vars[k]]]++] = r;
    }
  }
  // 3. The constraint sets: older poses, the newest pose, the landmarks.
  std::vector<int> cmember(nblocks);
  const int newest = g.pose_var.back();
  for (int c = 0; c < nblocks; ++c) {
    const int v = free_vars[c];
    cmember[c] = v == newest ? kNewestPose : g.isPose(v) ? kOlderPoses : kLandmarks;
  }
  // 4. CCOLAMD; should it fail, the sets in variable order.
  double knobs[CCOLAMD_KNOBS];
  int stats[CCOLAMD_STATS];
  ccolamd_set_defaults(knobs);
  std::vector<int> order(nblocks);
  if (nblocks > 0 && ccolamd(nrows, nblocks, static_cast<int>(A.size()), A.data(), p.data(), knobs,
                             stats, cmember.data())) {
    order.assign(p.begin(), p.begin() + nblocks);
  } else {
    for (int c = 0; c < nblocks; ++c) order[c] = c;
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return cmember[a] < cmember[b]; });
  }
  // 5. The columns in that order; the tail is the newest pose and the landmarks.
  IsamOrdering ordering;
  int col = 0;
  g.tail_vars.clear();
  for (int k = 0; k < nblocks; ++k) {
    const int v = free_vars[order[k]];
    if (cmember[order[k]] == kOlderPoses) ordering.tail_start = col + g.vars[v].dim;
    if (cmember[order[k]] > kOlderPoses) g.tail_vars.push_back(v);
    g.vars[v].col = col;
    col += g.vars[v].dim;
    ordering.blocks.push_back(v);
  }
  ordering.columns = col;
  ordering.chain_columns = g.vars[newest].col >= 0 ? g.vars[newest].dim : 0;
  if (ordering.chain_columns > 0 && g.vars[newest].col != ordering.tail_start)
    throw std::logic_error("isam-like: the newest pose is not the first tail column");
  return ordering;
}

}  // namespace ocslam::batch
