#pragma once
// Workloads shared by ocslam-bench (Google Benchmark micro figures) and ocslam-perf (the dataset
// and scaling table): the Victoria Park estimator loop, the bare rank-2 covariance downdate that
// bounds it from below, and synthetic states with M landmarks for the scaling study.
//
// Every figure is thread CPU time (CLOCK_THREAD_CPUTIME_ID), read once around a whole batch of
// calls: one read costs about as much as an EKF propagation on this kind of machine, so a clock
// read per step (as replay() does) is measured separately and reported as overhead.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "ocslam/core/cpu_clock.h"
#include "ocslam/core/recording.h"
#include "ocslam/estimators/estimator.h"

namespace ocslam::perf {

// Thread CPU time: core::threadCpuSeconds() (core/cpu_clock.h), the library's one clock.
/// Monotonic wall time in seconds.
double wallSeconds();

/// $OCSLAM_DATASETS if set, else the folder configured at build time.
std::string datasetsDir();
/// <datasets>/victoria_park_isam/victoria_park.txt
std::string victoriaParkPath();

/// The estimators of the performance tables, in report order (the Ideal-EKF needs truth).
const std::vector<std::string>& constantSizeEstimators();  // std-ekf ... oc-ukf

/// An estimator that does nothing: what replay() costs around the estimator calls.
std::unique_ptr<estimators::Estimator> makeNullEstimator();

/// The estimator loop of replay() in the order of docs/conventions.md (reset, then per step:
/// propagate with the previous step's control and the step's ids, observe each observation),
/// timed with one clock read at each end.
struct LoopRun {
  double cpu_s = 0;              ///< thread CPU time of the whole loop, reset included
  std::vector<int> update_dims;  ///< the state dimension n at every accepted update (if asked)
  int updates = 0, initializations = 0;
};
LoopRun runLoop(const core::Recording& recording, estimators::Estimator& estimator,
                bool record_update_dims = false);

/// The covariance update's lower bound: one symmetric rank-2 downdate P -= W W^T of an n x n
/// block for every n in `dims`, in order, with the kernel the filters use
/// (estimators::symmetricDowndate) on the layout SlamState uses (leading dimension `capacity`
/// rounded up to 8 doubles, columns and W on 64-byte boundaries). run() returns the thread CPU
/// seconds of the sequence.
class DowndateBound {
 public:
  explicit DowndateBound(int capacity);
  double run(const std::vector<int>& dims);
  /// The same sequence with Eigen's lower-triangle rankUpdate alone (half the arithmetic, no
  /// mirror, so not a valid update of the stored matrix): a reference for the arithmetic.
  double runEigenLowerOnly(const std::vector<int>& dims);
  /// The pre-optimisation path: Eigen's lower-triangle rankUpdate, then the column-by-column
  /// mirror onto the upper triangle.
  double runEigenWithMirror(const std::vector<int>& dims);
  /// One downdate at size n (for the micro benchmarks).
  void once(int n);

 private:
  Eigen::MatrixXd P_, W_;  // over-allocated; the aligned views start at rows p_off_, w_off_
  int p_off_ = 0, w_off_ = 0;
  double* p() { return P_.data() + p_off_; }
  double* w() { return W_.data() + w_off_; }
};

/// A synthetic recording for the scaling study: a circle whose every pose sees all M landmarks
/// (range-bearing, unicycle odometry), a few poses long.
core::Recording scalingRecording(int landmarks);

/// An estimator reset on `recording` with all M landmarks of its first step initialised, so
/// its state has n = 3 + 2M.
std::unique_ptr<estimators::Estimator> preparedEstimator(const std::string& name,
                                                         const core::Recording& recording);

/// Thread CPU seconds per call of `count` propagations (the recording's controls in turn, the
/// first step's ids as next ids) on a prepared estimator.
double timePropagations(estimators::Estimator& estimator, const core::Recording& recording,
                        int count);
/// Thread CPU seconds per call of `count` updates (the first step's observations in turn, all
/// of landmarks already in the state) on a prepared estimator.
double timeUpdates(estimators::Estimator& estimator, const core::Recording& recording, int count);

/// Peak resident set size of this process so far (getrusage ru_maxrss), in MiB.
double peakRssMiB();

/// Median of a non-empty sample (copied).
double median(std::vector<double> v);
/// Least-squares slope of log(y) against log(x).
double logLogSlope(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace ocslam::perf
