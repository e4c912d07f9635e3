#pragma once
// The process's heap policy for large numeric workspaces (docs/performance.md, "Heap policy").
//
// The smoother's batch steps allocate and free workspaces of megabytes many times per run
// (SuiteSparseQR's frontal stack, CHOLMOD's factor, the normal equations). With glibc's defaults
// such blocks are mapped from the kernel and handed back on every free, so each batch step pays
// for fresh pages again (page faults and their zeroing: a quarter of the raw Victoria Park
// run's CPU). Keeping freed memory in the heap makes later allocations reuse it.

namespace ocslam::core {

/// Serves allocations below 32 MiB from the heap and keeps freed memory there for reuse (glibc:
/// mallopt's mmap and trim thresholds raised); the process's peak resident size is unchanged,
/// its resident size no longer falls after a peak. No effect with another C library. Called by
/// app::runMain before any work.
void retainFreedMemory();

}  // namespace ocslam::core
