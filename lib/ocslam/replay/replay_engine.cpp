#include "ocslam/replay/replay_engine.h"

#include "ocslam/core/cpu_clock.h"

namespace ocslam::replay {

ReplayResult replay(const core::Recording& recording, estimators::Estimator& estimator,
                    const StepCallback& on_step) {
  ReplayOptions options;
  options.on_step = on_step;
  return replay(recording, estimator, options);
}

ReplayResult replay(const core::Recording& recording, estimators::Estimator& estimator,
                    const ReplayOptions& options) {
  association::DataAssociator* associator = options.associator;
  ReplayResult result;
  result.estimator = estimator.name();
  result.trajectory.reserve(recording.steps.size());
  std::vector<int> next_ids;
  std::vector<core::Observation> frame;
  // Only an estimator that reads them (the OC-EKF) is handed the next pose's ids.
  const bool looks_ahead = estimator.readsUpcomingLandmarkIds();
  const bool predict_next_ids = associator && options.predict_next_ids && looks_ahead;
  double cpu = 0.0, association_cpu = 0.0;

  double t0 = core::threadCpuSeconds();
  estimator.reset(recording);
  if (associator) associator->reset();
  cpu += core::threadCpuSeconds() - t0;
  if (associator) {
    result.associated = true;
    result.associated_ids.reserve(recording.measurementCount());
  }

  for (std::size_t k = 0; k < recording.steps.size(); ++k) {
    const core::Step& step = recording.steps[k];
    // With an associator the frame's ids are assigned here; without, the recording's are used.
    if (associator) frame = step.observations;  // reuses the buffer's capacity
    const std::vector<core::Observation>& observations = associator ? frame : step.observations;
    t0 = core::threadCpuSeconds();
    if (k > 0) {
      const core::Step& prev = recording.steps[k - 1];
      const double dt = step.t - prev.t;
      if (looks_ahead) {  // the ids of the pose about to be reached (docs/oc-ekf.md)
        next_ids.clear();
        if (!associator) {
          for (const core::Observation& obs : observations) next_ids.push_back(obs.landmark_id);
        } else if (predict_next_ids && !frame.empty()) {
          const double ta = core::threadCpuSeconds();
          associator->predictIds(estimator.predictNextFrame(prev.control, prev.Q, dt),
                                 *recording.measurement, frame, &next_ids);
          association_cpu += core::threadCpuSeconds() - ta;
        }
        estimator.setUpcomingLandmarkIds(next_ids);
      }
      estimator.propagate(prev.control, prev.Q, dt);
    }
    if (!associator) {
      for (const core::Observation& obs : observations) estimator.observe(obs);
    } else {
      const double ta = core::threadCpuSeconds();
      associator->associate(estimator.state(), *recording.measurement, frame);
      association_cpu += core::threadCpuSeconds() - ta;
      // Updates of mapped landmarks first, then the initialisations (at the updated pose).
      const estimators::SlamState& s = estimator.state();
      for (const core::Observation& obs : frame)
        if (obs.landmark_id >= 0 && s.slotOf(obs.landmark_id) >= 0) estimator.observe(obs);
      for (const core::Observation& obs : frame)
        if (obs.landmark_id >= 0 && s.slotOf(obs.landmark_id) < 0) estimator.observe(obs);
    }
    cpu += core::threadCpuSeconds() - t0;
    if (associator)
      for (const core::Observation& obs : frame) result.associated_ids.push_back(obs.landmark_id);

    const estimators::SlamState& s = estimator.state();
    result.trajectory.push_back({step.t, s.robot(), s.robotCov()});
    if (options.on_step) options.on_step(static_cast<int>(k), s);
  }
  const estimators::SlamState& s = estimator.state();
  for (int slot = 0; slot < s.landmarkCount(); ++slot)
    result.final_map[s.idAt(slot)] = {s.landmark(slot), s.landmarkCov(slot)};
  result.counters = estimator.counters();
  result.cpu_time_s = cpu;
  if (associator) {
    result.association = associator->counters();
    result.association_cpu_time_s = association_cpu;
  }
  return result;
}

}  // namespace ocslam::replay
