// The g2o reader and writer (io/g2o.h) and ocslam-convert (docs/formats.md, "g2o"): a
// hand-written file whose recording was worked out by hand, the writer's edges for each model
// against hand-computed numbers, refusals, and the Victoria Park graph through g2o and back.
// This file holds the unit-tier cases (tests/README.md); the topic's other tiers are in
// g2o_app_test.cpp, g2o_app_dataset_test.cpp, g2o_dataset_test.cpp.

#include "ocslam/io/g2o.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "g2o_fixtures.h"
#include "ocslam/core/angles.h"
#include "ocslam/core/input_error.h"
#include "ocslam/io/corner_log.h"
#include "ocslam/io/map_reference.h"
#include "ocslam/io/victoria_park_isam.h"
#include "ocslam/models/range_bearing_model.h"
#include "ocslam/models/relative_pose_model.h"
#include "ocslam/models/unicycle_model.h"
#include "ocslam/sim/simulator.h"
#include "test_support.h"
namespace ocslam {
namespace {

constexpr double kHalfPi = core::kPi / 2;

TEST(G2oLoader, HandWrittenGraphGivesTheHandComputedRecording) {
  TempDir dir;
  writeFile(dir / "hand.g2o", kHandWritten);
  const core::Recording rec = io::loadG2o(dir / "hand.g2o");
  EXPECT_EQ(rec.motion->name(), "relative-pose");
  EXPECT_EQ(rec.measurement->name(), "cartesian");
  ASSERT_EQ(rec.steps.size(), 2u);
  EXPECT_TRUE(rec.start.isApprox(Eigen::Vector3d(1, 2, 0)));
  EXPECT_DOUBLE_EQ(rec.steps[0].t, 0.0);
  EXPECT_DOUBLE_EQ(rec.steps[1].t, 1.0);
  ASSERT_EQ(rec.steps[0].control.size(), 3);
  EXPECT_DOUBLE_EQ(rec.steps[0].control(0), 1.0);
  EXPECT_DOUBLE_EQ(rec.steps[0].control(2), kHalfPi);
  const Eigen::Matrix3d Q = rec.steps[0].Q;
  const Eigen::Vector3d Q_diag(1.0, 0.25, 0.01);
  EXPECT_LT((Q - Eigen::Matrix3d(Q_diag.asDiagonal())).cwiseAbs().maxCoeff(), 1e-15) << Q;
  ASSERT_TRUE(rec.steps[0].observations.empty());
  ASSERT_EQ(rec.steps[1].observations.size(), 1u);
  const core::Observation& o = rec.steps[1].observations[0];
  EXPECT_EQ(o.landmark_id, 20);
  EXPECT_EQ(o.line, 7);
  EXPECT_DOUBLE_EQ(o.z(0), 3.0);
  EXPECT_DOUBLE_EQ(o.z(1), 4.0);
  Eigen::Matrix2d R;
  R << 2.0 / 3, -1.0 / 3, -1.0 / 3, 2.0 / 3;
  EXPECT_LT((o.R - R).cwiseAbs().maxCoeff(), 1e-15);
  // The convention, read back through the models: the odometry takes pose 10's vertex to pose
  // 11's, and the landmark seen from pose 11 is at the landmark vertex.
  const core::Pose2 b = rec.motion->propagate(rec.start, rec.steps[0].control, 1.0);
  EXPECT_LT((b - Eigen::Vector3d(2, 2, kHalfPi)).norm(), 1e-15);
  const MeasVec z = rec.measurement->predict(b, Eigen::Vector2d(-2, 5));
  EXPECT_LT((z - o.z).norm(), 1e-14);
}

TEST(G2oLoader, EdgesMayComeInAnyOrderAfterTheirVertices) {
  TempDir dir;
  // The landmark edge of pose 1 before any odometry; odometry 2 -> 0 -> 1 (ids need not be in
  // chain order); the first pose of the chain is 2.
  writeFile(dir / "order.g2o",
            "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 0 0 0\nVERTEX_SE2 2 5 6 0.25\nVERTEX_XY 7 1 1\n"
            "EDGE_SE2_XY 1 7 1 2 1 0 1\nEDGE_SE2 2 0 1 0 0 1 0 0 1 0 1\n"
            "EDGE_SE2 0 1 2 0 0 1 0 0 1 0 1\nEDGE_SE2_XY 2 7 3 4 1 0 1\n");
  const core::Recording rec = io::loadG2o(dir / "order.g2o");
  ASSERT_EQ(rec.steps.size(), 3u);
  EXPECT_TRUE(rec.start.isApprox(Eigen::Vector3d(5, 6, 0.25)));
  EXPECT_DOUBLE_EQ(rec.steps[1].control(0), 2.0);
  ASSERT_EQ(rec.steps[0].observations.size(), 1u);
  EXPECT_DOUBLE_EQ(rec.steps[0].observations[0].z(0), 3.0);
  ASSERT_EQ(rec.steps[2].observations.size(), 1u);
  EXPECT_DOUBLE_EQ(rec.steps[2].observations[0].z(0), 1.0);
  // The last pose's control is never applied; it keeps the previous noise.
  EXPECT_TRUE(rec.steps[2].control.isZero());
  EXPECT_TRUE(rec.steps[2].Q.isApprox(rec.steps[1].Q));
}

TEST(G2oLoader, LoopClosuresAndStrayPosesAreRefusedWithTheirLine) {
  TempDir dir;
  const std::string v = "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nVERTEX_SE2 2 2 0 0\n";
  const std::string e01 = "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n";
  writeFile(dir / "loop.g2o",
            v + e01 + "EDGE_SE2 1 2 1 0 0 1 0 0 1 0 1\n" + "EDGE_SE2 2 0 -2 0 0 1 0 0 1 0 1\n");
  writeFile(dir / "stray.g2o", v + e01);
  for (const auto& [file, line, text] :
       {std::tuple<std::string, int, std::string>{"loop.g2o", 6, "returns to pose 0"},
        {"stray.g2o", 3, "pose vertex 2 is not on the odometry chain"}}) {
    try {
      io::loadG2o(dir / file);
      ADD_FAILURE() << file << " loaded";
    } catch (const core::InputError& e) {
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  }
}

// ---- the writer's edges, against numbers computed by hand ---------------------------------

TEST(G2oWriter, RangeBearingBecomesAPointWithTheLinearisedInformation) {
  // z = (range 2, bearing pi/2), sigma_range 0.1, sigma_bearing 0.02: the point is (0, 2); along
  // the beam (y) the information is 1 / 0.1^2 = 100; across it (x) the sigma is
  // range * sigma_bearing = 0.04 and the information 1 / 0.0016 = 625.
  models::RangeBearingModel rb;
  MeasVec z(2);
  z << 2.0, kHalfPi;
  MeasCov R = MeasCov::Zero(2, 2);
  R(0, 0) = 0.01;
  R(1, 1) = 0.0004;
  const io::G2oPointEdge e = io::g2oPointEdge(rb, z, R);
  EXPECT_NEAR(e.measurement(0), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(e.measurement(1), 2.0);
  EXPECT_NEAR(e.information(0, 0), 625.0, 1e-9);
  EXPECT_NEAR(e.information(1, 1), 100.0, 1e-9);
  EXPECT_NEAR(e.information(0, 1), 0.0, 1e-9);
}

TEST(G2oWriter, UnicycleEdgeIsTheIncrementWithTheLateralSigmaInTheMeasuredFrame) {
  // v = 1 m/s, w = 0.5 rad/s for dt = 2 s: the increment is (2, 0, 1). With sv = 0.1, sw = 0.05
  // its covariance is diag(dt^2 0.01, 0, dt^2 0.0025) = diag(0.04, 0, 0.01); the sideways
  // direction gets lateral_sigma = 1e-3, so the information in pose i's frame is
  // diag(25, 1e6, 100). g2o's error is in the frame turned by dtheta = 1:
  // I = C(1)^T diag(25, 1e6) C(1) = [[25 c^2 + 1e6 s^2, (1e6 - 25) c s], [., 25 s^2 + 1e6 c^2]].
  models::UnicycleModel uni;
  ControlVec o(2);
  o << 1.0, 0.5;
  ControlCov Q = ControlCov::Zero(2, 2);
  Q(0, 0) = 0.01;
  Q(1, 1) = 0.0025;
  const io::G2oPoseEdge e = io::g2oPoseEdge(uni, o, Q, 2.0, 1e-3);
  EXPECT_DOUBLE_EQ(e.measurement(0), 2.0);
  EXPECT_DOUBLE_EQ(e.measurement(1), 0.0);
  EXPECT_DOUBLE_EQ(e.measurement(2), 1.0);
  const double c = std::cos(1.0), s = std::sin(1.0);
  EXPECT_NEAR(e.information(0, 0), 25 * c * c + 1e6 * s * s, 1e-6);
  EXPECT_NEAR(e.information(0, 1), (1e6 - 25) * c * s, 1e-6);
  EXPECT_NEAR(e.information(1, 1), 25 * s * s + 1e6 * c * c, 1e-6);
  EXPECT_NEAR(e.information(2, 2), 100.0, 1e-9);
  EXPECT_NEAR(e.information(0, 2), 0.0, 1e-9);
  EXPECT_NEAR(e.information(1, 2), 0.0, 1e-9);
}

/// A relative-pose / Cartesian recording of three poses, built by hand.
core::Recording handRecording() {
  core::Recording rec;
  rec.source = "hand";
  rec.motion = std::make_shared<models::RelativePoseModel>();
  rec.measurement = std::make_shared<models::CartesianModel>();
  rec.start = core::Pose2(1, 2, 0);
  rec.start_cov = 1e-10 * Eigen::Matrix3d::Identity();
  rec.steps.resize(3);
  for (int k = 0; k < 3; ++k) {
    rec.steps[k].t = k;
    rec.steps[k].control = ControlVec(3);
    rec.steps[k].Q = ControlCov::Zero(3, 3);
    rec.steps[k].Q.diagonal() << 1.0, 0.25, 0.01;
  }
  rec.steps[0].control << 1, 0, kHalfPi;  // to (2, 2, pi/2)
  rec.steps[1].control << 0, 1, 0;        // to (1, 2, pi/2)
  rec.steps[2].control << 0, 0, 0;
  core::Observation o;
  o.landmark_id = 42;
  o.z = MeasVec(2);
  o.z << 3, 4;
  o.R = MeasCov::Identity(2, 2) * 0.5;
  rec.steps[1].observations.push_back(o);  // seen from (2, 2, pi/2): at (-2, 5)
  o.z << 4, 3;
  rec.steps[2].observations.push_back(o);  // seen from (1, 2, pi/2): (1 - 3, 2 + 4) = (-2, 6)
  return rec;
}

TEST(G2oWriter, HandRecordingGivesTheHandComputedGraphAndReloads) {
  const core::Recording rec = handRecording();
  const std::string text = io::g2oText(rec);
  // Vertices at dead reckoning; landmark 42 becomes vertex 3 (after the 3 poses), at its first
  // sighting from pose 1.
  const std::vector<double> v1 = record(text, "VERTEX_SE2", "1");
  ASSERT_EQ(v1.size(), 3u);
  EXPECT_NEAR(v1[0], 2, 1e-15);
  EXPECT_NEAR(v1[1], 2, 1e-15);
  EXPECT_NEAR(v1[2], kHalfPi, 1e-15);
  const std::vector<double> v2 = record(text, "VERTEX_SE2", "2");
  ASSERT_EQ(v2.size(), 3u);
  EXPECT_NEAR(v2[0], 1, 1e-15);
  EXPECT_NEAR(v2[1], 2, 1e-15);
  const std::vector<double> l = record(text, "VERTEX_XY", "3");
  ASSERT_EQ(l.size(), 2u);
  EXPECT_NEAR(l[0], -2, 1e-14);
  EXPECT_NEAR(l[1], 5, 1e-14);
  // Odometry 0 -> 1 turns by pi/2, so its information diag(1, 4, 100) in pose 0's frame becomes
  // diag(4, 1, 100) in the measured frame.
  const std::vector<double> e = record(text, "EDGE_SE2", "0");
  ASSERT_EQ(e.size(), 10u);  // j, 3 measurement numbers, 6 information entries
  EXPECT_EQ(e[0], 1);
  EXPECT_EQ(e[1], 1);
  EXPECT_EQ(e[3], kHalfPi);
  const double expected_info[6] = {4, 0, 0, 1, 0, 100};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(e[4 + i], expected_info[i], 1e-12) << i;
  const std::vector<double> xy = record(text, "EDGE_SE2_XY", "1");
  ASSERT_EQ(xy.size(), 6u);
  EXPECT_EQ(xy[0], 3);  // the landmark's vertex id
  EXPECT_EQ(xy[1], 3);
  EXPECT_EQ(xy[2], 4);
  EXPECT_NEAR(xy[3], 2, 1e-15);  // information 1 / 0.5
  EXPECT_EQ(xy[4], 0);
  EXPECT_NEAR(xy[5], 2, 1e-15);
  EXPECT_NE(text.find("FIX 0\n"), std::string::npos);

  TempDir dir;
  writeFile(dir / "hand.g2o", text);
  const core::Recording back = io::loadG2o(dir / "hand.g2o");
  ASSERT_EQ(back.steps.size(), rec.steps.size());
  EXPECT_TRUE(back.start.isApprox(rec.start));
  for (std::size_t k = 0; k + 1 < rec.steps.size(); ++k) {
    EXPECT_EQ(back.steps[k].control, rec.steps[k].control) << k;
    EXPECT_LT((back.steps[k].Q - rec.steps[k].Q).cwiseAbs().maxCoeff(), 1e-14) << k;
  }
  ASSERT_EQ(back.steps[2].observations.size(), 1u);
  EXPECT_EQ(back.steps[2].observations[0].landmark_id, 3);
  EXPECT_EQ(back.steps[2].observations[0].z, rec.steps[2].observations[0].z);
  EXPECT_LT((back.steps[2].observations[0].R - rec.steps[2].observations[0].R).norm(), 1e-15);
}

TEST(G2oWriter, RefusesWhatTheFormatCannotHold) {
  core::Recording rec = handRecording();
  io::G2oWriteOptions truth;
  truth.vertices = io::G2oVertices::kTruth;
  EXPECT_THROW(io::g2oText(rec, truth), std::invalid_argument);  // no truth
  io::G2oWriteOptions estimates;
  estimates.vertices = io::G2oVertices::kEstimates;
  estimates.poses.assign(2, core::Pose2::Zero());
  EXPECT_THROW(io::g2oText(rec, estimates), std::invalid_argument);  // wrong count
  estimates.poses.assign(3, core::Pose2::Zero());
  EXPECT_THROW(io::g2oText(rec, estimates), std::invalid_argument);  // landmark 42 missing
  estimates.landmarks[42] = Eigen::Vector2d(7, 8);
  EXPECT_EQ(record(io::g2oText(rec, estimates), "VERTEX_XY", "3"), (std::vector<double>{7, 8}));
  rec.steps[2].observations[0].landmark_id = -1;
  EXPECT_THROW(io::g2oText(rec), std::invalid_argument);  // no correspondence
  rec = handRecording();
  rec.measurement = std::make_shared<models::BearingOnlyModel>();
  EXPECT_THROW(io::g2oText(rec), std::invalid_argument);
}

TEST(G2oWriter, SimulatedCornerLogReloadsAsItsIncrementsAndPoints) {
  sim::IndoorScenario sc;
  sc.loops = 1;
  const core::Recording rec = sim::simulate(sc, 3);
  io::G2oWriteOptions opt;
  opt.vertices = io::G2oVertices::kTruth;
  TempDir dir;
  io::writeG2o(rec, dir / "indoor.g2o", opt);
  const core::Recording back = io::loadG2o(dir / "indoor.g2o");
  ASSERT_EQ(back.steps.size(), rec.steps.size());
  EXPECT_EQ(back.measurementCount(), rec.measurementCount());
  EXPECT_EQ(back.landmarkCount(), rec.landmarkCount());
  EXPECT_LT((back.start - rec.truth[0]).norm(), 1e-12);
  for (std::size_t k = 0; k + 1 < rec.steps.size(); ++k) {
    const double dt = rec.steps[k + 1].t - rec.steps[k].t;
    const core::BodyIncrement inc = rec.motion->increment(rec.steps[k].control, dt);
    EXPECT_NEAR(back.steps[k].control(0), inc.d(0), 1e-12);
    EXPECT_NEAR(back.steps[k].control(2), inc.dphi, 1e-12);
    // The sideways sigma is the lateral floor; along the path it is v's sigma times dt.
    EXPECT_NEAR(std::sqrt(back.steps[k].Q(1, 1)), 1e-6, 1e-9) << k;
    EXPECT_NEAR(std::sqrt(back.steps[k].Q(0, 0)), std::sqrt(rec.steps[k].Q(0, 0)) * dt, 1e-9);
  }
  for (std::size_t k = 0; k < rec.steps.size(); ++k)
    for (std::size_t i = 0; i < rec.steps[k].observations.size(); ++i) {
      const Eigen::Vector2d r = rec.measurement->toRelative(rec.steps[k].observations[i].z);
      EXPECT_LT((back.steps[k].observations[i].z - r).norm(), 1e-12);
    }
}
}  // namespace

}  // namespace ocslam
