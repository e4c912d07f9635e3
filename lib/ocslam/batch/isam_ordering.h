#pragma once
// The block ordering of a batch step of the incremental smoother (docs/estimators.md,
// "Incremental smoothing (isam-like)", "Batch step: the ordering"): iSAM's COLAMD on the
// variable blocks with the newest pose and the landmarks last, here CCOLAMD (SuiteSparse) over
// the factor-by-variable block pattern with three constraint sets.
// Internal to batch/isam_like*.cpp and batch/isam16.cpp.

#include <vector>

#include "ocslam/batch/isam_graph.h"

namespace ocslam::batch {

/// The column order of R after a reordering.
struct IsamOrdering {
  std::vector<int> blocks;  ///< the free variables in column order
  int columns = 0;          ///< R's columns: the free variables' dimensions summed
  int tail_start = 0;       ///< first column of R's tail: the newest pose's, then the landmarks'
  int chain_columns = 0;    ///< the tail's chain group (the newest pose; 0 if it is held)
};

/// Orders the graph's free variables, the older poses (set 0) first, then the newest pose (1),
/// the landmarks last (2), each set by fill: sets every variable's first column and the graph's
/// tail_vars. Throws std::logic_error if the newest pose is not the tail's first column.
IsamOrdering reorder(IsamGraph* graph);

}  // namespace ocslam::batch
