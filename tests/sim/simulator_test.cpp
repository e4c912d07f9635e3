// The simulator (docs/simulation.md) and the ocslam-simulate app.
// This file holds the unit-tier cases (tests/README.md); the topic's other tiers are in
// simulator_app_test.cpp.

#include "ocslam/sim/simulator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "ocslam/core/angles.h"
#include "ocslam/io/corner_log.h"
#include "simulator_fixtures.h"
#include "test_support.h"
namespace ocslam {
namespace {

/// Mean and (population) variance of a sample.
struct Moments {
  double mean = 0.0, variance = 0.0;
  std::size_t n = 0;
};
Moments moments(const std::vector<double>& x) {
  Moments m;
  m.n = x.size();
  for (double v : x) m.mean += v;
  m.mean /= static_cast<double>(x.size());
  for (double v : x) m.variance += (v - m.mean) * (v - m.mean);
  m.variance /= static_cast<double>(x.size());
  return m;
}

/// Loose bounds for n standard-normal samples: |mean| < 5/sqrt(n) and the variance within
/// 5 standard deviations (sqrt(2/n)) of 1, plus 0.02 for the odd heavy tail.
void expectStandardNormal(const std::vector<double>& x, const std::string& what) {
  ASSERT_GE(x.size(), 500u) << what;
  const Moments m = moments(x);
  const double n = static_cast<double>(m.n);
  EXPECT_LT(std::abs(m.mean), 5.0 / std::sqrt(n)) << what << ": mean " << m.mean;
  EXPECT_NEAR(m.variance, 1.0, 5.0 * std::sqrt(2.0 / n) + 0.02)
      << what << ": variance " << m.variance << " over " << m.n;
}

// ---- determinism -------------------------------------------------------------------------------

TEST(Simulator, SameSeedGivesIdenticalRecordings) {
  const sim::CircleScenario circle = shortCircle();
  EXPECT_EQ(io::cornerLogText(sim::simulate(circle, 17)),
            io::cornerLogText(sim::simulate(circle, 17)));
  sim::IndoorScenario indoor;
  indoor.loops = 1;
  EXPECT_EQ(io::cornerLogText(sim::simulate(indoor, 17)),
            io::cornerLogText(sim::simulate(indoor, 17)));
}

TEST(Simulator, DifferentSeedsGiveDifferentNoiseOnTheSameMap) {
  const sim::CircleScenario circle = shortCircle();
  const core::Recording a = sim::simulate(circle, 1), b = sim::simulate(circle, 2);
  ASSERT_EQ(a.steps.size(), b.steps.size());
  std::size_t differing_controls = 0;
  for (std::size_t k = 0; k < a.steps.size(); ++k)
    differing_controls += a.steps[k].control != b.steps[k].control;
  EXPECT_EQ(differing_controls, a.steps.size());
  // Same truth, so the same landmarks are in view; every measured value differs.
  ASSERT_EQ(a.measurementCount(), b.measurementCount());
  std::size_t differing_measurements = 0;
  for (std::size_t k = 0; k < a.steps.size(); ++k)
    for (std::size_t i = 0; i < a.steps[k].observations.size(); ++i)
      differing_measurements += a.steps[k].observations[i].z(0) != b.steps[k].observations[i].z(0);
  EXPECT_EQ(differing_measurements, a.measurementCount());
  EXPECT_GT(a.measurementCount(), 0u);
  // The map comes from map_seed only, the truth from the commands only.
  EXPECT_EQ(a.truth_landmarks, b.truth_landmarks);
  EXPECT_EQ(a.truth, b.truth);

  sim::CircleScenario other_map = circle;
  other_map.map_seed = 2;
  const core::Recording c = sim::simulate(other_map, 1);
  EXPECT_NE(a.truth_landmarks.at(0), c.truth_landmarks.at(0));
  EXPECT_EQ(a.truth, c.truth);
}

TEST(Simulator, SeedEqualToMapSeedDoesNotCorrelateNoiseWithTheMap) {
  // The streams are separated by a tag: seed 1 with map seed 1 must not reuse the map draws.
  sim::CircleScenario s = shortCircle(1);
  const core::Recording rec = sim::simulate(s, s.map_seed);
  const core::Recording other = sim::simulate(s, s.map_seed + 1);
  EXPECT_NE(rec.steps[0].control, other.steps[0].control);
  EXPECT_EQ(rec.truth_landmarks, other.truth_landmarks);
}

// ---- Table I (Section VII-A) -------------------------------------------------------------------

TEST(Simulator, Table1HasThePapersSetup) {
  const sim::CircleScenario s;
  const core::Recording rec = sim::simulate(s, 1);
  // 10 loops at w = v / r = 0.25 / 10 rad/s and dt = 1 s: round(10 * 2 pi / 0.025) + 1.
  const std::size_t expected_poses = 2514;
  EXPECT_EQ(sim::poseCount(s), expected_poses);
  ASSERT_EQ(rec.steps.size(), expected_poses);
  // Independently of that count: the true heading turns through the 10 loops, to within the
  // one step of 0.025 rad that the rounding can add or drop.
  double turned = 0;
  for (std::size_t k = 1; k < rec.truth.size(); ++k)
    turned += core::wrapAngle(rec.truth[k](2) - rec.truth[k - 1](2));
  EXPECT_NEAR(turned, 10 * 2 * kPi, 0.025);
  ASSERT_TRUE(rec.hasTruth());
  EXPECT_EQ(rec.steps.back().t, 2513.0);
  EXPECT_EQ(rec.motion->name(), "unicycle");
  EXPECT_EQ(rec.measurement->name(), "range-bearing");
  EXPECT_EQ(rec.start, core::Pose2::Zero());
  EXPECT_EQ(rec.truth[0], core::Pose2::Zero());
  EXPECT_DOUBLE_EQ(rec.start_cov(0, 0), 1e-6);
  EXPECT_DOUBLE_EQ(rec.start_cov(2, 2), 1e-8);
  // sigma = 2% v per wheel: sv = sigma/sqrt(2), sw = sqrt(2) sigma / a.
  const double sigma = 0.02 * 0.25;
  for (const core::Step& step : rec.steps) {
    ASSERT_NEAR(std::sqrt(step.Q(0, 0)), sigma / std::sqrt(2.0), 1e-15);
    ASSERT_NEAR(std::sqrt(step.Q(1, 1)), std::sqrt(2.0) * sigma / 0.5, 1e-15);
    ASSERT_EQ(step.Q(0, 1), 0.0);
    for (const core::Observation& obs : step.observations)
      ASSERT_NEAR(std::sqrt(obs.R(1, 1)), 10.0 * kPi / 180.0, 1e-15);
  }
  ASSERT_EQ(rec.truth_landmarks.size(), 20u);
  int id = 0;
  for (const auto& [lm, p] : rec.truth_landmarks) EXPECT_EQ(lm, id++);
  EXPECT_EQ(rec.landmarkCount(), 20u);  // every landmark is seen at some point
  EXPECT_TRUE(rec.known.empty());
}

TEST(Simulator, NoiseFreeCircleTruthLiesOnTheCircle) {
  sim::CircleScenario s;
  s.noise = false;
  const core::Recording rec = sim::simulate(s, 1);
  const sim::Circle circle = sim::trajectoryCircle(s);
  EXPECT_NEAR(circle.radius, 10.0, 1e-3);  // v/w, up to the discretisation
  EXPECT_NEAR(circle.centre.x(), 0.125, 1e-12);
  EXPECT_NEAR(circle.centre.y(), 10.0, 1e-3);

  // Independently: the circumcircle of three truth poses far apart.
  const auto circumcentre = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                               const Eigen::Vector2d& c) {
    const double d =
        2 * (a.x() * (b.y() - c.y()) + b.x() * (c.y() - a.y()) + c.x() * (a.y() - b.y()));
    const double a2 = a.squaredNorm(), b2 = b.squaredNorm(), c2 = c.squaredNorm();
    return Eigen::Vector2d(
        (a2 * (b.y() - c.y()) + b2 * (c.y() - a.y()) + c2 * (a.y() - b.y())) / d,
        (a2 * (c.x() - b.x()) + b2 * (a.x() - c.x()) + c2 * (b.x() - a.x())) / d);
  };
  const Eigen::Vector2d centre =
      circumcentre(rec.truth[0].head<2>(), rec.truth[80].head<2>(), rec.truth[170].head<2>());
  EXPECT_NEAR((centre - circle.centre).norm(), 0.0, 1e-9);

  for (std::size_t k = 0; k < rec.truth.size(); ++k) {
    ASSERT_NEAR((rec.truth[k].head<2>() - circle.centre).norm(), circle.radius, 1e-9) << k;
    ASSERT_NEAR(rec.truth[k](2), core::wrapAngle(0.025 * static_cast<double>(k)), 1e-9) << k;
    ASSERT_EQ(rec.steps[k].control(0), 0.25);
    ASSERT_EQ(rec.steps[k].control(1), 0.025);
  }
  // Zero noise: every measurement is exactly h(truth).
  for (std::size_t k = 0; k < rec.steps.size(); ++k)
    for (const core::Observation& obs : rec.steps[k].observations) {
      const MeasVec h =
          rec.measurement->predict(rec.truth[k], rec.truth_landmarks.at(obs.landmark_id));
      ASSERT_NEAR(obs.z(0), h(0), 1e-12);
      ASSERT_NEAR(core::wrapAngle(obs.z(1) - h(1)), 0.0, 1e-12);
    }
  // Ten loops end back near the start.
  EXPECT_LT(rec.truth.back().head<2>().norm(), 0.3);
}

TEST(Simulator, CircleLandmarksLieInTheAnnuliUniformlyByArea) {
  std::size_t inside = 0, total = 0;
  for (std::uint64_t map_seed = 1; map_seed <= 20; ++map_seed) {
    sim::CircleScenario s = shortCircle(1);
    s.map_seed = map_seed;
    const core::Recording rec = sim::simulate(s, 1);
    const sim::Circle circle = sim::trajectoryCircle(s);
    ASSERT_EQ(rec.truth_landmarks.size(), 20u);
    for (const auto& [id, p] : rec.truth_landmarks) {
      const double r = (p - circle.centre).norm();
      const bool in_inner = r >= circle.radius - 5.0 && r <= circle.radius - 0.5;
      const bool in_outer = r >= circle.radius + 0.5 && r <= circle.radius + 5.0;
      ASSERT_TRUE(in_inner || in_outer) << "landmark " << id << " at radius " << r;
      inside += in_inner;
      ++total;
    }
  }
  // Uniform by area: P(inner) = (9.5^2 - 5^2) / ((9.5^2 - 5^2) + (15^2 - 10.5^2)) = 0.3625.
  // 400 draws: sd 9.6, so +-45 is more than 4.5 sd.
  EXPECT_NEAR(static_cast<double>(inside), 0.3625 * static_cast<double>(total), 45.0);
}

TEST(Simulator, CircleMeasuresExactlyTheLandmarksWithinSensingRange) {
  const sim::CircleScenario s;
  const core::Recording rec = sim::simulate(s, 3);
  std::size_t in_range = 0;
  for (std::size_t k = 0; k < rec.steps.size(); ++k) {
    std::set<int> measured;
    for (const core::Observation& obs : rec.steps[k].observations) {
      const double d = (rec.truth_landmarks.at(obs.landmark_id) - rec.truth[k].head<2>()).norm();
      ASSERT_GE(d, 0.5) << "pose " << k;
      ASSERT_LE(d, 5.0) << "pose " << k;
      measured.insert(obs.landmark_id);
    }
    for (const auto& [id, p] : rec.truth_landmarks) {
      const double d = (p - rec.truth[k].head<2>()).norm();
      if (d >= 0.5 && d <= 5.0) {
        ++in_range;
        ASSERT_TRUE(measured.count(id)) << "landmark " << id << " in range but not measured";
      }
    }
  }
  EXPECT_EQ(in_range, rec.measurementCount());
  EXPECT_GT(rec.measurementCount(), 2000u);
}

TEST(Simulator, CircleNoiseMatchesTheWrittenSigmas) {
  const sim::CircleScenario s;
  const core::Recording rec = sim::simulate(s, 11);
  std::vector<double> v_err, w_err, range_err, bearing_err;
  for (std::size_t k = 0; k < rec.steps.size(); ++k) {
    const core::Step& step = rec.steps[k];
    v_err.push_back((step.control(0) - s.v) / std::sqrt(step.Q(0, 0)));
    w_err.push_back((step.control(1) - s.w) / std::sqrt(step.Q(1, 1)));
    for (const core::Observation& obs : step.observations) {
      const MeasVec h =
          rec.measurement->predict(rec.truth[k], rec.truth_landmarks.at(obs.landmark_id));
      ASSERT_NEAR(std::sqrt(obs.R(0, 0)), 0.1 * h(0), 1e-12);  // 10% of the true distance
      range_err.push_back((obs.z(0) - h(0)) / std::sqrt(obs.R(0, 0)));
      bearing_err.push_back(core::wrapAngle(obs.z(1) - h(1)) / std::sqrt(obs.R(1, 1)));
    }
  }
  expectStandardNormal(v_err, "v");
  expectStandardNormal(w_err, "w");
  expectStandardNormal(range_err, "range");
  expectStandardNormal(bearing_err, "bearing");
  // v and w noise come from independent wheels: uncorrelated.
  double cross = 0.0;
  for (std::size_t i = 0; i < v_err.size(); ++i) cross += v_err[i] * w_err[i];
  EXPECT_LT(std::abs(cross / static_cast<double>(v_err.size())), 0.1);
}

TEST(Simulator, InvalidScenariosAreRejected) {
  sim::CircleScenario circle;
  circle.loops = 0;
  EXPECT_THROW(sim::simulate(circle, 1), std::invalid_argument);
  circle = sim::CircleScenario();
  circle.landmark_max_offset = 12.0;  // beyond the circle's centre
  EXPECT_THROW(sim::simulate(circle, 1), std::invalid_argument);
  circle = sim::CircleScenario();
  circle.wheel_noise_fraction = 0.0;
  EXPECT_THROW(sim::simulate(circle, 1), std::invalid_argument);

  sim::IndoorScenario indoor;
  indoor.known_landmarks = 64;
  EXPECT_THROW(sim::simulate(indoor, 1), std::invalid_argument);
  indoor = sim::IndoorScenario();
  indoor.landmarks = 400;  // 160 m of wall cannot hold 400 corners 0.5 m apart
  EXPECT_THROW(sim::simulate(indoor, 1), std::invalid_argument);
  indoor = sim::IndoorScenario();
  indoor.corridor_half_width = 10.0;
  EXPECT_THROW(sim::simulate(indoor, 1), std::invalid_argument);
}

// ---- indoor (Section VIII-A) -------------------------------------------------------------------

double distanceToSquareBoundary(const Eigen::Vector2d& p, double lo, double hi) {
  const double dx = std::min(std::abs(p.x() - lo), std::abs(p.x() - hi));
  const double dy = std::min(std::abs(p.y() - lo), std::abs(p.y() - hi));
  const bool within_x = p.x() >= lo - 1e-12 && p.x() <= hi + 1e-12;
  const bool within_y = p.y() >= lo - 1e-12 && p.y() <= hi + 1e-12;
  double d = 1e300;
  if (within_y) d = std::min(d, dx);
  if (within_x) d = std::min(d, dy);
  return d;
}

TEST(Simulator, IndoorHasElevenLoopsAroundTheSquareAndSixtyThreeCorners) {
  const sim::IndoorScenario s;
  const core::Recording rec = sim::simulate(s, 1);
  ASSERT_TRUE(rec.hasTruth());
  EXPECT_EQ(rec.steps.size(), sim::poseCount(s));
  EXPECT_EQ(rec.steps.size(), 11u * 4u * (50u + 4u) + 1u);

  // 11 loops: the heading turns by 11 * 2 pi in total and the robot is back at the start 11
  // times; it never leaves the square path.
  double turned = 0.0;
  int returns = 0;
  for (std::size_t k = 1; k < rec.truth.size(); ++k) {
    turned += core::wrapAngle(rec.truth[k](2) - rec.truth[k - 1](2));
    if (rec.truth[k].head<2>().norm() < 1e-6 && rec.truth[k - 1].head<2>().norm() > 1e-6) ++returns;
    ASSERT_LT(distanceToSquareBoundary(rec.truth[k].head<2>(), 0.0, 20.0), 1e-9) << k;
  }
  EXPECT_NEAR(turned, 11 * 2 * kPi, 1e-9);
  EXPECT_EQ(returns, 11);
  EXPECT_LT(rec.truth.back().head<2>().norm(), 1e-9);

  // 63 corners on the walls, 1.5 m either side of the path, at least 0.5 m apart.
  ASSERT_EQ(rec.truth_landmarks.size(), 63u);
  std::vector<Eigen::Vector2d> corners;
  for (const auto& [id, p] : rec.truth_landmarks) {
    const double to_wall =
        std::min(distanceToSquareBoundary(p, -1.5, 21.5), distanceToSquareBoundary(p, 1.5, 18.5));
    EXPECT_LT(to_wall, 1e-12) << "landmark " << id;
    corners.push_back(p);
  }
  for (std::size_t i = 0; i < corners.size(); ++i)
    for (std::size_t j = i + 1; j < corners.size(); ++j)
      EXPECT_GE((corners[i] - corners[j]).norm(), 0.5) << i << " " << j;
  EXPECT_EQ(rec.truth_landmarks.at(0), Eigen::Vector2d(-1.5, -1.5));
  EXPECT_EQ(rec.truth_landmarks.at(6), Eigen::Vector2d(18.5, 18.5));

  // 20 KNOWN corners, the 8 wall corners among them, at their true positions.
  ASSERT_EQ(rec.known.size(), 20u);
  for (int id = 0; id < 8; ++id) EXPECT_EQ(rec.known.count(id), 1u) << id;
  for (const auto& [id, known] : rec.known) {
    EXPECT_EQ(known.p, rec.truth_landmarks.at(id));
    EXPECT_EQ(known.sigma, 0.01);
  }
  EXPECT_EQ(rec.landmarkCount(), 63u);
  // The paper's run has 11392 measurements of 63 corners.
  EXPECT_GT(rec.measurementCount(), 8000u);
  EXPECT_LT(rec.measurementCount(), 15000u);
}

/// True if some of n+1 points evenly spaced on a-b lies strictly inside [lo, hi]^2.
bool sampledSegmentInsideBox(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double lo,
                             double hi, int n) {
  for (int i = 0; i <= n; ++i) {
    const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(i) / n);
    if (p.x() > lo && p.x() < hi && p.y() > lo && p.y() < hi) return true;
  }
  return false;
}

TEST(Simulator, IndoorLaserSeesOnlyCornersInRangeInFrontAndInSight) {
  sim::IndoorScenario s;
  s.loops = 2;
  s.noise = false;
  const core::Recording rec = sim::simulate(s, 1);
  std::size_t occluded = 0, behind = 0;
  for (std::size_t k = 0; k < rec.steps.size(); ++k) {
    const core::Pose2& x = rec.truth[k];
    std::set<int> measured;
    for (const core::Observation& obs : rec.steps[k].observations) {
      measured.insert(obs.landmark_id);
      EXPECT_GE(obs.z(0), 0.3);
      EXPECT_LE(obs.z(0), 6.0);
      EXPECT_LE(std::abs(obs.z(1)), kPi / 2);
    }
    for (const auto& [id, p] : rec.truth_landmarks) {
      const MeasVec h = rec.measurement->predict(x, p);
      if (h(0) < 0.3 || h(0) > 6.0) {
        ASSERT_FALSE(measured.count(id));
        continue;
      }
      if (std::abs(h(1)) > kPi / 2) {
        ASSERT_FALSE(measured.count(id));
        ++behind;
        continue;
      }
      if (measured.count(id)) {
        // In sight: the segment stays out of the block (allowing the 1 cm wall margin).
        EXPECT_FALSE(sampledSegmentInsideBox(x.head<2>(), p, 1.52, 18.48, 10000))
            << "pose " << k << " sees " << id << " through the block";
      } else {
        ++occluded;
        EXPECT_TRUE(sampledSegmentInsideBox(x.head<2>(), p, 1.5, 18.5, 10000))
            << "pose " << k << " misses " << id << " in range, in front and in sight";
      }
    }
  }
  EXPECT_GT(occluded, 0u);  // the test sees both kinds of hidden corner
  EXPECT_GT(behind, 0u);
}

TEST(Simulator, IndoorNoiseMatchesTheWrittenSigmas) {
  const sim::IndoorScenario s;
  const core::Recording rec = sim::simulate(s, 5);
  std::vector<double> v_err, w_err, range_err, bearing_err;
  for (std::size_t k = 0; k + 1 < rec.steps.size(); ++k) {
    const core::Step& step = rec.steps[k];
    // The commanded velocities: the displacement and turn to the next true pose.
    const double v_true = (rec.truth[k + 1].head<2>() - rec.truth[k].head<2>()).norm();
    const double w_true = core::wrapAngle(rec.truth[k + 1](2) - rec.truth[k](2));
    v_err.push_back((step.control(0) - v_true) / std::sqrt(step.Q(0, 0)));
    w_err.push_back((step.control(1) - w_true) / std::sqrt(step.Q(1, 1)));
    for (const core::Observation& obs : step.observations) {
      const MeasVec h =
          rec.measurement->predict(rec.truth[k], rec.truth_landmarks.at(obs.landmark_id));
      ASSERT_NEAR(std::sqrt(obs.R(0, 0)), 0.03 + 0.01 * h(0), 5e-7 + 1e-15);
      ASSERT_NEAR(std::sqrt(obs.R(1, 1)), 0.0175, 1e-15);
      range_err.push_back((obs.z(0) - h(0)) / std::sqrt(obs.R(0, 0)));
      bearing_err.push_back(core::wrapAngle(obs.z(1) - h(1)) / std::sqrt(obs.R(1, 1)));
    }
  }
  const double sigma = 0.004;
  EXPECT_NEAR(std::sqrt(rec.steps[0].Q(0, 0)), sigma / std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(std::sqrt(rec.steps[0].Q(1, 1)), std::sqrt(2.0) * sigma / 0.4, 1e-15);
  expectStandardNormal(v_err, "v");
  expectStandardNormal(w_err, "w");
  expectStandardNormal(range_err, "range");
  expectStandardNormal(bearing_err, "bearing");
}

TEST(Simulator, IndoorOutputsHaveTheSensorResolution) {
  const core::Recording rec = sim::simulate(sim::IndoorScenario(), 1);
  const auto onGrid = [](double x) { return std::abs(x * 1e6 - std::round(x * 1e6)) < 1e-6; };
  for (const core::Step& step : rec.steps) {
    ASSERT_TRUE(onGrid(step.control(0)) && onGrid(step.control(1)));
    for (const core::Observation& obs : step.observations)
      ASSERT_TRUE(onGrid(obs.z(0)) && onGrid(obs.z(1)) && onGrid(std::sqrt(obs.R(0, 0))));
  }
  testing::TempDir dir;
  io::writeCornerLog(rec, dir / "indoor.clog");
  EXPECT_LT(std::filesystem::file_size(dir / "indoor.clog"), 1'000'000u);
}

TEST(Simulator, CheckedInIndoorRecordingIsWhatTheSimulatorWrites) {
  // data/indoor.clog = ocslam-simulate --scenario indoor --seed 1 (data/README.md).
  const std::string path = testing::sourceDir() + "/data/indoor.clog";
  ASSERT_TRUE(std::filesystem::exists(path));
  const std::string checked_in = testing::readFile(path);
  const std::string simulated = io::cornerLogText(sim::simulate(sim::IndoorScenario(), 1));
  if (checked_in != simulated) {  // report the first differing line, not 850 kB of text
    std::size_t at = 0;
    while (at < checked_in.size() && at < simulated.size() && checked_in[at] == simulated[at]) ++at;
    const std::size_t line = 1 + std::count(checked_in.begin(), checked_in.begin() + at, '\n');
    ADD_FAILURE() << "data/indoor.clog differs from the simulator's output from line " << line
                  << ": regenerate it (data/README.md) after changing the simulator";
  }
  const core::Recording rec = io::loadCornerLog(path);
  EXPECT_EQ(rec.steps.size(), 2377u);
  EXPECT_EQ(rec.known.size(), 20u);
  EXPECT_TRUE(rec.hasTruth());
  std::size_t measurements = 0;  // quoted in data/README.md and docs/formats.md
  for (const core::Step& s : rec.steps) measurements += s.observations.size();
  EXPECT_EQ(measurements, 10731u);
}
}  // namespace

}  // namespace ocslam
