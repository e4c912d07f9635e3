#include "perf_common.h"

#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>

#include "ocslam/estimators/slam_state.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/sim/simulator.h"

namespace ocslam::perf {
namespace {

class NullEstimator final : public estimators::Estimator {
 public:
  NullEstimator() : Estimator({}) {}
  std::string name() const override { return "null"; }
  void propagate(const ControlVec&, const ControlCov&, double) override { ++step_; }
  estimators::ObservationOutcome observe(const core::Observation&) override {
    return estimators::ObservationOutcome::kSkipped;
  }
};

std::vector<int> firstStepIds(const core::Recording& recording) {
  std::vector<int> ids;
  for (const core::Observation& obs : recording.steps.at(0).observations)
    ids.push_back(obs.landmark_id);
  return ids;
}

/// Rows to skip so that `p` plus them is on a 64-byte boundary.
int alignedOffset(const double* p) {
  const auto addr = reinterpret_cast<std::uintptr_t>(p);
  return static_cast<int>(((64 - addr % 64) % 64) / sizeof(double));
}

}  // namespace

double wallSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string datasetsDir() {
  const char* env = std::getenv("OCSLAM_DATASETS");
  return env && *env ? std::string(env) : std::string(OCSLAM_DATASETS_DEFAULT);
}

std::string victoriaParkPath() { return datasetsDir() + "/victoria_park_isam/victoria_park.txt"; }

const std::vector<std::string>& constantSizeEstimators() {
  static const std::vector<std::string> names = {"std-ekf", "fej-ekf", "oc-ekf", "std-ukf",
                                                 "oc-ukf"};
  return names;
}

std::unique_ptr<estimators::Estimator> makeNullEstimator() {
  return std::make_unique<NullEstimator>();
}

LoopRun runLoop(const core::Recording& recording, estimators::Estimator& estimator,
                bool record_update_dims) {
  LoopRun run;
  if (record_update_dims) run.update_dims.reserve(recording.measurementCount());
  std::vector<int> next_ids;
  next_ids.reserve(64);
  const double t0 = core::threadCpuSeconds();
  estimator.reset(recording);
  for (std::size_t k = 0; k < recording.steps.size(); ++k) {
    const core::Step& step = recording.steps[k];
    if (k > 0) {
      next_ids.clear();
      for (const core::Observation& obs : step.observations) next_ids.push_back(obs.landmark_id);
      const core::Step& prev = recording.steps[k - 1];
      estimator.setUpcomingLandmarkIds(next_ids);
      estimator.propagate(prev.control, prev.Q, step.t - prev.t);
    }
    for (const core::Observation& obs : step.observations) {
      const int n = estimator.state().dim();
      const estimators::ObservationOutcome outcome = estimator.observe(obs);
      if (outcome == estimators::ObservationOutcome::kUpdated) {
        ++run.updates;
        if (record_update_dims) run.update_dims.push_back(n);
      } else if (outcome == estimators::ObservationOutcome::kInitialized) {
        ++run.initializations;
      }
    }
  }
  run.cpu_s = core::threadCpuSeconds() - t0;
  return run;
}

DowndateBound::DowndateBound(int capacity) {
  const int ld = (capacity + 7) / 8 * 8 + 8;
  P_ = Eigen::MatrixXd::Constant(ld, capacity, 0.5);
  P_.diagonal().array() += 1.0;
  W_ = 1e-6 * Eigen::MatrixXd::Random(ld, 2);
  p_off_ = alignedOffset(P_.data());
  w_off_ = alignedOffset(W_.data());
}

double DowndateBound::run(const std::vector<int>& dims) {
  const double t0 = core::threadCpuSeconds();
  for (int n : dims) estimators::symmetricDowndate(p(), P_.outerStride(), n, w(), W_.rows(), 2);
  return core::threadCpuSeconds() - t0;
}

void DowndateBound::once(int n) {
  estimators::symmetricDowndate(p(), P_.outerStride(), n, w(), W_.rows(), 2);
}

double DowndateBound::runEigenLowerOnly(const std::vector<int>& dims) {
  const double t0 = core::threadCpuSeconds();
  for (int n : dims)
    P_.block(p_off_, 0, n, n)
        .selfadjointView<Eigen::Lower>()
        .rankUpdate(W_.block(w_off_, 0, n, 2), -1.0);
  return core::threadCpuSeconds() - t0;
}

double DowndateBound::runEigenWithMirror(const std::vector<int>& dims) {
  const double t0 = core::threadCpuSeconds();
  for (int n : dims) {
    auto C = P_.block(p_off_, 0, n, n);
    C.selfadjointView<Eigen::Lower>().rankUpdate(W_.block(w_off_, 0, n, 2), -1.0);
    for (int j = 1; j < n; ++j) C.block(0, j, j, 1) = C.block(j, 0, 1, j).transpose();
  }
  return core::threadCpuSeconds() - t0;
}

core::Recording scalingRecording(int landmarks) {
  sim::CircleScenario sc;
  sc.landmarks = landmarks;
  sc.loops = 1;
  sc.v = 5.0;  // radius v / w = 10 m as in Table I, 13 poses a loop
  sc.w = 0.5;
  sc.min_range = 0.0;
  sc.max_range = 100.0;  // every landmark is within 2 R + 5 m of every pose
  sc.range_noise_fraction = 0.01;
  sc.bearing_noise = 0.01;
  return sim::simulate(sc, 1);
}

std::unique_ptr<estimators::Estimator> preparedEstimator(const std::string& name,
                                                         const core::Recording& recording) {
  auto est = registry::makeEstimator(name, {});
  est->reset(recording);
  for (const core::Observation& obs : recording.steps.at(0).observations) est->observe(obs);
  if (est->state().landmarkCount() != static_cast<int>(recording.steps[0].observations.size()))
    throw std::logic_error("scaling: not every landmark was initialised");
  return est;
}

double timePropagations(estimators::Estimator& estimator, const core::Recording& recording,
                        int count) {
  const std::vector<int> ids = firstStepIds(recording);
  const std::size_t steps = recording.steps.size() - 1;
  const double t0 = core::threadCpuSeconds();
  for (int c = 0; c < count; ++c) {
    const core::Step& prev = recording.steps[c % steps];
    const core::Step& next = recording.steps[c % steps + 1];
    estimator.setUpcomingLandmarkIds(ids);
    estimator.propagate(prev.control, prev.Q, next.t - prev.t);
  }
  return (core::threadCpuSeconds() - t0) / count;
}

double timeUpdates(estimators::Estimator& estimator, const core::Recording& recording, int count) {
  const std::vector<core::Observation>& obs = recording.steps.at(0).observations;
  const double t0 = core::threadCpuSeconds();
  for (int c = 0; c < count; ++c) estimator.observe(obs[c % obs.size()]);
  return (core::threadCpuSeconds() - t0) / count;
}

double peakRssMiB() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

double median(std::vector<double> v) {
  if (v.empty()) throw std::logic_error("median of nothing");
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

double logLogSlope(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t k = std::min(x.size(), y.size());
  if (k < 2) return 0.0;
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < k; ++i) {
    mx += std::log(x[i]);
    my += std::log(y[i]);
  }
  mx /= k;
  my /= k;
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < k; ++i) {
    const double dx = std::log(x[i]) - mx;
    sxy += dx * (std::log(y[i]) - my);
    sxx += dx * dx;
  }
  return sxy / sxx;
}

}  // namespace ocslam::perf
