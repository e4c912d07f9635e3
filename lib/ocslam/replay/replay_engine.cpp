#include "ocslam/replay/replay_engine.h"

#include <time.h>

namespace ocslam::replay {

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

ReplayResult replay(const core::Recording& recording, estimators::Estimator& estimator,
                    const StepCallback& on_step) {
  ReplayResult result;
  result.estimator = estimator.name();
  result.trajectory.reserve(recording.steps.size());
  std::vector<int> next_ids;
  double cpu = 0.0;

  double t0 = threadCpuSeconds();
  estimator.reset(recording);
  cpu += threadCpuSeconds() - t0;

  for (std::size_t k = 0; k < recording.steps.size(); ++k) {
    const core::Step& step = recording.steps[k];
    next_ids.clear();
    for (const core::Observation& obs : step.observations) next_ids.push_back(obs.landmark_id);
    t0 = threadCpuSeconds();
    if (k > 0) {
      const core::Step& prev = recording.steps[k - 1];
      estimator.propagate(prev.control, prev.Q, step.t - prev.t, next_ids);
    }
    for (const core::Observation& obs : step.observations) estimator.observe(obs);
    cpu += threadCpuSeconds() - t0;

    const estimators::SlamState& s = estimator.state();
    result.trajectory.push_back({step.t, s.robot(), s.robotCov()});
    if (on_step) on_step(static_cast<int>(k), s);
  }
  const estimators::SlamState& s = estimator.state();
  for (int slot = 0; slot < s.landmarkCount(); ++slot)
    result.final_map[s.idAt(slot)] = {s.landmark(slot), s.landmarkCov(slot)};
  result.counters = estimator.counters();
  result.cpu_time_s = cpu;
  return result;
}

}  // namespace ocslam::replay
