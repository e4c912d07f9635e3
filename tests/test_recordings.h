#pragma once
// Small recordings several suites build: a straight line of noise-free unicycle odometry and
// a one-loop Table I circle written as a corner log.

#include <Eigen/Core>
#include <memory>
#include <string>

#include "ocslam/core/recording.h"
#include "ocslam/io/corner_log.h"
#include "ocslam/models/range_bearing_model.h"
#include "ocslam/models/unicycle_model.h"
#include "ocslam/sim/simulator.h"
#include "test_support.h"

namespace ocslam::testing {

/// Unicycle odometry at `v` m/s straight along x from the origin, steps 1 s apart, range-bearing
/// measurement model; no observations unless the test adds them.
inline core::Recording straightLine(int poses, double v = 1.0) {
  core::Recording rec;
  rec.source = "straight line";
  rec.motion = std::make_shared<models::UnicycleModel>();
  rec.measurement = std::make_shared<models::RangeBearingModel>();
  rec.start_cov = Eigen::Vector3d(1e-4, 1e-4, 1e-5).asDiagonal();
  for (int k = 0; k < poses; ++k) {
    core::Step s;
    s.t = k;
    s.control = ControlVec(2);
    s.control << v, 0.0;
    s.Q = Eigen::Vector2d(1e-4, 1e-4).asDiagonal();
    rec.steps.push_back(s);
  }
  return rec;
}

/// One loop of the Table I circle (run seed 4) written to DIR/small.clog; returns the path.
inline std::string smallRecording(const TempDir& dir) {
  sim::CircleScenario sc;
  sc.loops = 1;
  const std::string path = dir / "small.clog";
  io::writeCornerLog(sim::simulate(sc, 4), path);
  return path;
}

}  // namespace ocslam::testing
