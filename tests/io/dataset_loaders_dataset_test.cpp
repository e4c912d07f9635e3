// Dataset loaders (Victoria Park graph, Victoria Park raw, UTIAS MRCLAM): golden counts on the
// shipped files (read at run time from datasetsDir(); skipped when a folder is absent),
// truncation, and malformed inputs written to a temporary folder.
// This file holds the dataset-tier cases (tests/README.md); the topic's other tiers are in
// dataset_loaders_test.cpp.

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <functional>
#include <set>
#include <string>

#include "ocslam/batch/map_problem.h"
#include "ocslam/core/angles.h"
#include "ocslam/core/input_error.h"
#include "ocslam/io/mrclam.h"
#include "ocslam/io/victoria_park_isam.h"
#include "ocslam/io/victoria_park_raw.h"
#include "ocslam/models/ackermann_model.h"
#include "ocslam/models/unicycle_model.h"
#include "ocslam/replay/map_initial_guess.h"
#include "test_support.h"
namespace ocslam {
namespace {

using ocslam::testing::datasetAvailable;
using ocslam::testing::datasetsDir;
using ocslam::testing::TempDir;
using ocslam::testing::writeFile;

#define SKIP_WITHOUT(folder) \
  if (!datasetAvailable(folder)) GTEST_SKIP() << "dataset folder " << folder << " is absent"

// ---------------------------------------------------------------------------------------------
// Victoria Park graph (iSAM / GTSAM text)

const std::string kVictoriaGraph = "victoria_park_isam/victoria_park.txt";
const std::string kVictoriaGraphSqrtInfo = "victoria_park_isam/victoriaPark_isam_sqrtinfo.txt";

TEST(VictoriaParkGraphLoader, GoldenCountsOnTheShippedFile) {
  SKIP_WITHOUT(kVictoriaGraph);
  const core::Recording rec = io::loadVictoriaParkGraph(datasetsDir() + "/" + kVictoriaGraph);
  EXPECT_EQ(rec.steps.size(), 6969u);
  EXPECT_EQ(rec.landmarkCount(), 151u);
  EXPECT_EQ(rec.measurementCount(), 3640u);
  EXPECT_EQ(rec.motion->name(), "relative-pose");
  EXPECT_EQ(rec.measurement->name(), "cartesian");
  EXPECT_FALSE(rec.hasTruth());

  // SOURCE.md: sum of dx = 4026.22 m, sum of dth = -4.468 rad; at most 2 observations per pose,
  // 3331 poses with at least one.
  double sum_dx = 0, sum_dth = 0;
  int observed_poses = 0;
  std::size_t most = 0;
  for (std::size_t k = 0; k + 1 < rec.steps.size(); ++k) {
    sum_dx += rec.steps[k].control(0);
    sum_dth += rec.steps[k].control(2);
  }
  for (std::size_t k = 0; k < rec.steps.size(); ++k) {
    EXPECT_EQ(rec.steps[k].t, static_cast<double>(k));
    observed_poses += rec.steps[k].observations.empty() ? 0 : 1;
    most = std::max(most, rec.steps[k].observations.size());
  }
  EXPECT_NEAR(sum_dx, 4026.22, 0.01);
  EXPECT_NEAR(sum_dth, -4.468, 0.001);
  EXPECT_EQ(observed_poses, 3331);
  EXPECT_EQ(most, 2u);

  // Poses 0..4 are steps 0..4; "LANDMARK 4 5 11.5387 -3.2007 0.4 0 0.4" is the first sighting.
  ASSERT_EQ(rec.steps[4].observations.size(), 1u);
  const core::Observation& first = rec.steps[4].observations[0];
  EXPECT_EQ(first.landmark_id, 5);
  EXPECT_EQ(first.z(0), 11.5387);
  EXPECT_EQ(first.z(1), -3.2007);
  EXPECT_TRUE(first.R.isApprox(0.4 * Eigen::Matrix2d::Identity()));
  EXPECT_TRUE(
      rec.steps[0].Q.isApprox(Eigen::Vector3d(1e-4, 4e-6, 4e-6).asDiagonal().toDenseMatrix()));
  EXPECT_EQ(rec.start, core::Pose2::Zero());
  EXPECT_TRUE(rec.start_cov.isApprox(1e-10 * Eigen::Matrix3d::Identity()));
}

TEST(VictoriaParkGraphLoader, SqrtInformationCopyGivesTheSameProblem) {
  SKIP_WITHOUT(kVictoriaGraph);
  SKIP_WITHOUT(kVictoriaGraphSqrtInfo);
  const core::Recording cov = io::loadVictoriaParkGraph(datasetsDir() + "/" + kVictoriaGraph);
  io::VictoriaGraphOptions sqrt_info;
  sqrt_info.noise = io::NoiseFormat::SqrtInformation;
  const core::Recording info =
      io::loadVictoriaParkGraph(datasetsDir() + "/" + kVictoriaGraphSqrtInfo, sqrt_info);
  ASSERT_EQ(info.steps.size(), cov.steps.size());
  for (std::size_t k = 0; k < cov.steps.size(); ++k) {
    const core::Step &a = cov.steps[k], &b = info.steps[k];
    ASSERT_EQ(a.control, b.control) << "step " << k;
    ASSERT_TRUE(b.Q.isApprox(a.Q, 1e-6)) << "step " << k << "\n" << a.Q << "\n" << b.Q;
    ASSERT_EQ(a.observations.size(), b.observations.size());
    for (std::size_t i = 0; i < a.observations.size(); ++i) {
      ASSERT_EQ(a.observations[i].landmark_id, b.observations[i].landmark_id);
      ASSERT_EQ(a.observations[i].z, b.observations[i].z);
      ASSERT_TRUE(b.observations[i].R.isApprox(a.observations[i].R, 1e-6));
    }
  }
  // Read with the wrong interpretation, the numbers mean something very different.
  const core::Recording wrong =
      io::loadVictoriaParkGraph(datasetsDir() + "/" + kVictoriaGraph, sqrt_info);
  EXPECT_NEAR(wrong.steps[0].Q(0, 0), 1e8, 1.0);
}

TEST(VictoriaParkGraphLoader, MaxPosesTruncatesTheChain) {
  SKIP_WITHOUT(kVictoriaGraph);
  const std::string path = datasetsDir() + "/" + kVictoriaGraph;
  const core::Recording full = io::loadVictoriaParkGraph(path);
  io::VictoriaGraphOptions options;
  options.max_poses = 200;
  const core::Recording cut = io::loadVictoriaParkGraph(path, options);
  ASSERT_EQ(cut.steps.size(), 200u);
  std::size_t sightings = 0;
  for (std::size_t k = 0; k < cut.steps.size(); ++k) {
    EXPECT_EQ(cut.steps[k].control, full.steps[k].control);  // the last one too
    ASSERT_EQ(cut.steps[k].observations.size(), full.steps[k].observations.size());
    sightings += full.steps[k].observations.size();
  }
  EXPECT_EQ(cut.measurementCount(), sightings);
  EXPECT_GT(sightings, 0u);
  options.max_poses = 1;
  EXPECT_EQ(io::loadVictoriaParkGraph(path, options).steps.size(), 1u);
}

// ---------------------------------------------------------------------------------------------
// UTIAS MRCLAM

struct MrclamGolden {
  const char* dataset;
  int robot;
  int odometry_rows, measurement_rows, landmark, robots, unknown;
};

// SOURCE.md of mrclam7 and mrclam1: rows, landmark / robot sightings, unknown barcodes.
const MrclamGolden kMrclamGolden[] = {
    {"mrclam7", 1, 58598, 3228, 2578, 650, 0},  {"mrclam7", 2, 60936, 4518, 3818, 700, 0},
    {"mrclam7", 3, 55085, 5399, 4425, 965, 9},  {"mrclam7", 4, 62207, 2377, 1822, 555, 0},
    {"mrclam7", 5, 59787, 4760, 3424, 1336, 0}, {"mrclam1", 1, 97890, 5723, 4771, 952, 0},
    {"mrclam1", 2, 94826, 6699, 5543, 1156, 0}, {"mrclam1", 3, 97351, 8742, 6771, 1969, 2},
    {"mrclam1", 4, 100012, 3991, 3269, 722, 0}, {"mrclam1", 5, 100726, 8792, 7137, 1654, 1},
};

TEST(MrclamLoader, GoldenCountsOnEveryRobot) {
  for (const MrclamGolden& g : kMrclamGolden) {
    if (!datasetAvailable(g.dataset)) continue;
    SCOPED_TRACE(std::string(g.dataset) + " robot " + std::to_string(g.robot));
    io::MrclamOptions options;
    options.robot = g.robot;
    io::MrclamReport report;
    const core::Recording rec = io::loadMrclam(datasetsDir() + "/" + g.dataset, options, &report);
    EXPECT_EQ(report.odometry_rows, g.odometry_rows);
    EXPECT_EQ(report.measurement_rows, g.measurement_rows);
    EXPECT_EQ(report.robot_sightings_dropped, g.robots);
    EXPECT_EQ(report.unknown_barcodes_dropped, g.unknown);
    EXPECT_EQ(report.outside_odometry_dropped, 0);
    EXPECT_EQ(report.landmark_sightings, g.landmark);
    EXPECT_EQ(static_cast<int>(rec.measurementCount()), g.landmark);
    EXPECT_EQ(rec.truth_landmarks.size(), 15u);
    EXPECT_EQ(static_cast<int>(rec.steps.size()),
              g.odometry_rows - report.odometry_rows_merged + report.measurement_poses_inserted);
    EXPECT_EQ(rec.motion->name(), "unicycle");
    EXPECT_EQ(rec.measurement->name(), "range-bearing");
    for (std::size_t k = 1; k < rec.steps.size(); ++k)
      ASSERT_GT(rec.steps[k].t, rec.steps[k - 1].t);
    const bool complete = std::string(g.dataset) == "mrclam7";
    EXPECT_EQ(rec.hasTruth(), complete);
    EXPECT_EQ(report.has_truth, complete);
    if (!complete) {
      EXPECT_EQ(rec.start, core::Pose2::Zero());
    }
  }
  if (!datasetAvailable("mrclam7") && !datasetAvailable("mrclam1")) GTEST_SKIP();
}

TEST(MrclamLoader, Mrclam7Robot1AgreesWithVicon) {
  SKIP_WITHOUT("mrclam7");
  io::MrclamReport report;
  const core::Recording rec = io::loadMrclam(datasetsDir() + "/mrclam7", {}, &report);
  ASSERT_TRUE(rec.hasTruth());
  EXPECT_EQ(report.truth_rows, 58389);
  EXPECT_EQ(report.truth_steps_clamped, 1);  // the last odometry row is 7 ms after Vicon ends
  EXPECT_EQ(rec.start, rec.truth.front());
  EXPECT_NEAR(rec.start(0), 2.2, 0.3);  // Robot1_Groundtruth.dat starts at (2.21, 4.23)
  EXPECT_EQ(report.measurement_poses_inserted, 1563);  // measured: sightings between rows
  EXPECT_EQ(rec.steps.size(), 58598u + 1563u);

  // Measurements predicted from the interpolated Vicon pose and the surveyed landmarks agree
  // with the noise levels in SOURCE.md (sigma_range ~ 0.125 m, sigma_bearing ~ 0.0275 rad):
  // a wrong time alignment or a late attachment would inflate the bearing residuals.
  double sum_r2 = 0, sum_b2 = 0;
  int n = 0;
  for (std::size_t k = 0; k < rec.steps.size(); ++k)
    for (const core::Observation& obs : rec.steps[k].observations) {
      const auto lm = rec.truth_landmarks.find(obs.landmark_id);
      ASSERT_NE(lm, rec.truth_landmarks.end());
      const MeasVec e =
          rec.measurement->difference(obs.z, rec.measurement->predict(rec.truth[k], lm->second));
      sum_r2 += e(0) * e(0);
      sum_b2 += e(1) * e(1);
      ++n;
    }
  ASSERT_EQ(n, 2578);
  EXPECT_LT(std::sqrt(sum_b2 / n), 0.05);
  EXPECT_LT(std::sqrt(sum_r2 / n), 0.3);

  // Noise: Q = diag(q_v / dt, q_w / dt).
  const double dt = rec.steps[1].t - rec.steps[0].t;
  EXPECT_NEAR(rec.steps[0].Q(0, 0), 1.5e-4 / dt, 1e-12);
  EXPECT_NEAR(rec.steps[0].Q(1, 1), 1.9e-3 / dt, 1e-12);
  EXPECT_EQ(rec.steps[0].Q(0, 1), 0.0);
  EXPECT_NEAR(
      rec.steps[0].observations.empty() ? 0.125 * 0.125 : rec.steps[0].observations[0].R(0, 0),
      0.125 * 0.125, 1e-15);
}

TEST(MrclamLoader, MaxPosesTruncates) {
  SKIP_WITHOUT("mrclam7");
  const core::Recording full = io::loadMrclam(datasetsDir() + "/mrclam7");
  io::MrclamOptions options;
  options.max_poses = 3000;
  const core::Recording cut = io::loadMrclam(datasetsDir() + "/mrclam7", options);
  ASSERT_EQ(cut.steps.size(), 3000u);
  ASSERT_EQ(cut.truth.size(), 3000u);
  std::size_t sightings = 0;
  for (std::size_t k = 0; k < 3000; ++k) {
    EXPECT_EQ(cut.steps[k].t, full.steps[k].t);
    EXPECT_EQ(cut.steps[k].control, full.steps[k].control);
    EXPECT_EQ(cut.steps[k].observations.size(), full.steps[k].observations.size());
    EXPECT_EQ(cut.truth[k], full.truth[k]);
    sightings += full.steps[k].observations.size();
  }
  EXPECT_EQ(cut.measurementCount(), sightings);
}

// Leave-one-out on mrclam7: the other four robots' Vicon calibrates robot 1's odometry.
TEST(MrclamLoader, Mrclam7OdometryScaleLeaveOneOut) {
  SKIP_WITHOUT("mrclam7");
  const io::OdometryScale fit = io::fitOdometryScale(datasetsDir() + "/mrclam7", 1);
  EXPECT_EQ(fit.robots, (std::vector<int>{2, 3, 4, 5}));
  EXPECT_GT(fit.windows, 1000);
  EXPECT_GT(fit.v_scale, 0.8);  // the commanded speed overstates the motion
  EXPECT_LT(fit.v_scale, 0.97);
  EXPECT_GT(fit.w_scale, 0.8);
  EXPECT_LT(fit.w_scale, 0.97);
}

// The resection on real data: on every robot of mrclam7, resected from the five surveyed
// landmarks Table III gives as KNOWN and the odometry as recorded (as on mrclam1), START lies
// within three resected sigmas of the Vicon pose (which the resection never reads).
TEST(MrclamLoader, Mrclam7ResectedStartAgreesWithVicon) {
  SKIP_WITHOUT("mrclam7");
  for (int robot = 1; robot <= 5; ++robot) {
    SCOPED_TRACE("robot " + std::to_string(robot));
    io::MrclamOptions opt;
    opt.robot = robot;
    opt.known_subjects = {6, 9, 11, 16, 19};
    opt.start = io::MrclamOptions::Start::kResection;
    io::MrclamReport report;
    const core::Recording rec = io::loadMrclam(datasetsDir() + "/mrclam7", opt, &report);
    ASSERT_TRUE(rec.hasTruth());
    const double dxy = (rec.start.head<2>() - rec.truth.front().head<2>()).norm();
    const double dphi = std::abs(core::wrapAngle(rec.start(2) - rec.truth.front()(2)));
    std::printf("robot %d: resected START %.3f m, %.4f rad from Vicon (%d sightings, %.1f s)\n",
                robot, dxy, dphi, report.resection.sightings, report.resection.window_s);
    EXPECT_LT(dxy, 3 * opt.resected_sigma_xy);
    EXPECT_LT(dphi, 3 * opt.resected_sigma_phi);
  }
}

// A data problem of this copy of mrclam1 (docs/datasets.md, "Table III on MRCLAM"): a MAP of
// robot 1's first 20000 poses, without KNOWN landmarks, matches the survey rigidly to within a
// metre on 13 landmarks (0.6 m at worst), but puts subject 11 where the survey has 17 and 17
// where it has 11, 6 m away. So neither may be a KNOWN prior there.
TEST(MrclamLoader, Mrclam1SurveyHasSubjects11And17Swapped) {
  SKIP_WITHOUT("mrclam1");
  io::MrclamOptions opt;
  opt.max_poses = 20000;
  const core::Recording rec = io::loadMrclam(datasetsDir() + "/mrclam1", opt);
  batch::MapOptions map;
  const batch::MapResult result = replay::solveMapFromGuesses(rec, map);
  ASSERT_TRUE(result.summary.converged);
  const auto& survey = rec.truth_landmarks;
  // Rigid fit (2-D Procrustes) of the MAP's landmarks onto the survey, 11 and 17 left out.
  std::vector<int> ids;
  for (const auto& [id, p] : result.landmarks)
    if (id != 11 && id != 17 && survey.count(id)) ids.push_back(id);
  ASSERT_GE(ids.size(), 10u);
  Eigen::Vector2d mc = Eigen::Vector2d::Zero(), sc = Eigen::Vector2d::Zero();
  for (int id : ids) {
    mc += result.landmarks.at(id);
    sc += survey.at(id);
  }
  mc /= static_cast<double>(ids.size());
  sc /= static_cast<double>(ids.size());
  double dot = 0, cross = 0;
  for (int id : ids) {
    const Eigen::Vector2d a = result.landmarks.at(id) - mc, b = survey.at(id) - sc;
    dot += a.dot(b);
    cross += a.x() * b.y() - a.y() * b.x();
  }
  const double th = std::atan2(cross, dot);
  const Eigen::Matrix2d rot =
      (Eigen::Matrix2d() << std::cos(th), -std::sin(th), std::sin(th), std::cos(th)).finished();
  auto inSurvey = [&](int id) {
    return Eigen::Vector2d(rot * (result.landmarks.at(id) - mc) + sc);
  };
  for (int id : ids) EXPECT_LT((inSurvey(id) - survey.at(id)).norm(), 1.0) << "subject " << id;
  ASSERT_TRUE(result.landmarks.count(11) && result.landmarks.count(17));
  EXPECT_GT((inSurvey(11) - survey.at(11)).norm(), 3.0);
  EXPECT_GT((inSurvey(17) - survey.at(17)).norm(), 3.0);
  EXPECT_LT((inSurvey(11) - survey.at(17)).norm(), 1.0);
  EXPECT_LT((inSurvey(17) - survey.at(11)).norm(), 1.0);
}

// ---------------------------------------------------------------------------------------------
// Victoria Park raw

TEST(VictoriaParkRawLoader, GoldenCountsOnTheShippedFiles) {
  SKIP_WITHOUT("victoria_park_raw/vp_laser_trees.txt");
  const std::string dir = datasetsDir() + "/victoria_park_raw";
  const io::VictoriaRawData data = io::loadVictoriaParkRaw(dir);
  EXPECT_EQ(data.odometry.size(), 61945u);
  EXPECT_EQ(data.scans.size(), 7249u);
  EXPECT_EQ(data.detectionCount(), 52974u);
  EXPECT_EQ(data.gps.size(), 4466u);
  std::size_t non_empty = 0, most = 0;
  double min_b = 10, max_b = -10;
  for (const io::VictoriaLaserScan& s : data.scans) {
    non_empty += s.detections.empty() ? 0 : 1;
    most = std::max(most, s.detections.size());
    for (const io::VictoriaTreeDetection& d : s.detections) {
      min_b = std::min(min_b, d.bearing);
      max_b = std::max(max_b, d.bearing);
    }
  }
  EXPECT_EQ(non_empty, 7230u);  // SOURCE.md
  EXPECT_EQ(most, 18u);
  // Laser angles 0.11..3.09 rad become vehicle bearings of about -1.46..+1.52 rad.
  EXPECT_NEAR(min_b, 0.11 - core::kPi / 2, 0.01);
  EXPECT_NEAR(max_b, 3.09 - core::kPi / 2, 0.01);
  EXPECT_NEAR(data.odometry.front().t, 21.94, 1e-9);
  EXPECT_NEAR(data.gps.front().x, -67.649, 1e-3);

  // The recording: one step per frame; with the filters opened every detection is kept.
  io::VictoriaRawOptions all;
  all.min_range = 0;
  all.max_range = 1e9;
  all.min_diameter = 0;
  all.max_diameter = 1e9;
  const core::Recording rec = io::toRecording(data, all);
  EXPECT_EQ(rec.steps.size(), 7249u);
  EXPECT_EQ(rec.measurementCount(), 52974u);
  EXPECT_EQ(rec.motion->name(), "ackermann");
  EXPECT_EQ(rec.measurement->name(), "range-bearing");
  EXPECT_TRUE(rec.truth.empty());
  EXPECT_EQ(rec.landmarkCount(), 1u);  // only id -1: no correspondences
  EXPECT_EQ(rec.steps[0].observations[0].landmark_id, -1);
  EXPECT_NEAR(rec.start(0), -67.649, 1e-3);
  EXPECT_NEAR(rec.start(1), -41.714, 1e-3);
  EXPECT_NEAR(rec.start(2), 36.0 * core::kPi / 180.0, 1e-12);

  // The default window (1 < r < 30 m, 0.05 <= d <= 1 m) keeps fewer detections.
  const core::Recording filtered = io::toRecording(data);
  EXPECT_LT(filtered.measurementCount(), rec.measurementCount());
  EXPECT_GT(filtered.measurementCount(), 10000u);
  for (const core::Step& s : filtered.steps)
    for (const core::Observation& o : s.observations) {
      ASSERT_GT(o.z(0), 1.0);
      ASSERT_LT(o.z(0), 30.0);
    }
}

TEST(VictoriaParkRawLoader, FrameAveragedControlsReproduceTheSampledDeadReckoning) {
  SKIP_WITHOUT("victoria_park_raw/vp_odometry.txt");
  const io::VictoriaRawData data = io::loadVictoriaParkRaw(datasetsDir() + "/victoria_park_raw");
  const io::VictoriaRawOptions options;
  const core::Recording rec = io::toRecording(data, options);
  const models::AckermannModel car(options.car);

  // Reference: every 40 Hz sample held until the next, integrated one by one.
  core::Pose2 x_ref = rec.start;
  double centre_path = 0;
  const double t0 = rec.steps.front().t, t1 = rec.steps.back().t;
  for (std::size_t j = 0; j + 1 < data.odometry.size(); ++j) {
    const io::VictoriaOdometrySample& s = data.odometry[j];
    const double a = std::max(s.t, t0), b = std::min(data.odometry[j + 1].t, t1);
    ControlVec o(2);
    o << s.speed, s.steering;
    centre_path += std::abs(car.centreSpeed(s.speed, s.steering)) * (data.odometry[j + 1].t - s.t);
    if (b > a) x_ref = car.propagate(x_ref, o, b - a);
  }
  // SOURCE.md: integrating vc over all samples gives 4026.6 m (the graph's path length too).
  EXPECT_NEAR(centre_path, 4026.6, 0.5);

  // The recording: one propagation per frame with the time-averaged control.
  core::Pose2 x = rec.start;
  double frame_path = 0;
  for (std::size_t k = 0; k + 1 < rec.steps.size(); ++k) {
    const double dt = rec.steps[k + 1].t - rec.steps[k].t;
    const core::Step& s = rec.steps[k];
    frame_path += std::abs(car.centreSpeed(s.control(0), s.control(1))) * dt;
    x = rec.motion->propagate(x, s.control, dt);
    // Q carries the 40 Hz per-sample noise over dt / 0.025 samples.
    ASSERT_NEAR(s.Q(0, 0), 0.25 * 0.025 / dt, 1e-12);
  }
  EXPECT_NEAR(frame_path / centre_path, 1.0, 2e-3);
  // Measured: 3.1 m apart after 4 km (0.08 %), headings 0.004 rad apart.
  EXPECT_LT((x.head<2>() - x_ref.head<2>()).norm(), 0.0025 * centre_path)
      << "per-sample " << x_ref.transpose() << " per-frame " << x.transpose();
  EXPECT_LT(std::abs(core::wrapAngle(x(2) - x_ref(2))), 0.02);
}
}  // namespace

}  // namespace ocslam
