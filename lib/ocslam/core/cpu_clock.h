#pragma once
// The one clock every CPU-time figure of ocslam is read from: the calling thread's CPU time
// (CLOCK_THREAD_CPUTIME_ID), so that estimators running in parallel threads of a Monte-Carlo
// study are each charged only their own work (docs/performance.md).

namespace ocslam::core {

/// CPU time of the calling thread, in seconds.
double threadCpuSeconds();

}  // namespace ocslam::core
