// Dataset loaders (Victoria Park graph, Victoria Park raw, UTIAS MRCLAM): golden counts on the
// shipped files (read at run time from datasetsDir(); skipped when a folder is absent),
// truncation, and malformed inputs written to a temporary folder.
// This file holds the unit-tier cases (tests/README.md); the topic's other tiers are in
// dataset_loaders_dataset_test.cpp.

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

// ---------------------------------------------------------------------------------------------
// Error helpers

/// Expects `load` to throw an InputError whose message contains "name:line:".
void expectInputError(const std::function<void()>& load, const std::string& name, int line) {
  const std::string where = name + ":" + std::to_string(line) + ":";
  try {
    load();
    ADD_FAILURE() << "no InputError, expected one at " << where;
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(where), std::string::npos)
        << "message '" << e.what() << "' does not contain '" << where << "'";
  }
}

TEST(VictoriaParkGraphLoader, NoiseFormatNames) {
  EXPECT_EQ(io::noiseFormatFromName("covariance"), io::NoiseFormat::Covariance);
  EXPECT_EQ(io::noiseFormatFromName("sqrt-information"), io::NoiseFormat::SqrtInformation);
  EXPECT_FALSE(io::noiseFormatFromName("information").has_value());
  EXPECT_STREQ(io::noiseFormatName(io::NoiseFormat::SqrtInformation), "sqrt-information");
}

TEST(VictoriaParkGraphLoader, SmallGraphInBothNoiseFormats) {
  TempDir dir;
  writeFile(dir / "cov.txt",
            "ODOMETRY 10 11 1 0 0.1  0.04 0.01 0 0.09 0 0.01\n"
            "LANDMARK 11 3 4 -2  0.25 0 1\n"
            "ODOMETRY 11 2 0.5 0.1 0  0.04 0.01 0 0.09 0 0.01\n"
            "LANDMARK 11 3 3 -1  0.25 0 1\n");
  writeFile(dir / "info.txt",
            "ODOMETRY 10 11 1 0 0.1  2 0 0 4 0 5\n"
            "LANDMARK 11 3 4 -2  2 1 4\n"
            "ODOMETRY 11 2 0.5 0.1 0  2 0 0 4 0 5\n");
  const core::Recording rec = io::loadVictoriaParkGraph(dir / "cov.txt");
  ASSERT_EQ(rec.steps.size(), 3u);
  EXPECT_EQ(rec.steps[1].observations.size(), 2u);  // both sightings from pose 11 (step 1)
  EXPECT_EQ(rec.steps[0].Q(0, 1), 0.01);
  EXPECT_EQ(rec.steps[0].Q(1, 0), 0.01);
  EXPECT_EQ(rec.steps[2].control, ControlVec::Zero(3));  // no ODOMETRY leaves the last pose
  EXPECT_EQ(rec.steps[2].Q, rec.steps[1].Q);

  io::VictoriaGraphOptions info;
  info.noise = io::NoiseFormat::SqrtInformation;
  const core::Recording r = io::loadVictoriaParkGraph(dir / "info.txt", info);
  Eigen::Matrix2d R;  // upper-triangular square-root information
  R << 2, 1, 0, 4;
  EXPECT_TRUE(
      Eigen::Matrix2d(r.steps[1].observations[0].R).isApprox((R.transpose() * R).inverse(), 1e-12));
  EXPECT_TRUE(
      Eigen::Matrix3d(r.steps[0].Q)
          .isApprox(Eigen::Vector3d(1 / 4.0, 1 / 16.0, 1 / 25.0).asDiagonal().toDenseMatrix(),
                    1e-12));
}

TEST(VictoriaParkGraphLoader, MalformedInputsNameFileAndLine) {
  TempDir dir;
  const std::string odo01 = "ODOMETRY 0 1 1 0 0 0.0001 0 0 4e-06 0 4e-06\n";
  const std::string odo12 = "ODOMETRY 1 2 1 0 0 0.0001 0 0 4e-06 0 4e-06\n";
  struct Case {
    const char* what;
    std::string text;
    int line;
    io::NoiseFormat noise = io::NoiseFormat::Covariance;
  };
  const std::vector<Case> cases = {
      {"empty file", "", 1},
      {"only blank lines", "\n\n", 3},
      {"unknown tag", odo01 + "VERTEX2 1 0 0 0\n", 2},
      {"lower-case tag", "odometry 0 1 1 0 0 0.0001 0 0 4e-06 0 4e-06\n", 1},
      {"odometry field count", odo01 + "ODOMETRY 1 2 1 0 0 0.0001 0 0 4e-06 0\n", 2},
      {"landmark field count", odo01 + "LANDMARK 1 5 3 4 0.4 0 0.4 9\n", 2},
      {"NaN", odo01 + "ODOMETRY 1 2 nan 0 0 0.0001 0 0 4e-06 0 4e-06\n", 2},
      {"Inf", odo01 + "LANDMARK 1 5 inf 4 0.4 0 0.4\n", 2},
      {"garbage number", odo01 + "LANDMARK 1 5 3x 4 0.4 0 0.4\n", 2},
      {"negative id", "ODOMETRY -1 1 1 0 0 0.0001 0 0 4e-06 0 4e-06\n", 1},
      {"fractional id", "ODOMETRY 0 1.5 1 0 0 0.0001 0 0 4e-06 0 4e-06\n", 1},
      {"chain break", odo01 + "ODOMETRY 2 3 1 0 0 0.0001 0 0 4e-06 0 4e-06\n", 2},
      {"chain returns", odo01 + odo12 + "ODOMETRY 2 1 1 0 0 0.0001 0 0 4e-06 0 4e-06\n", 3},
      {"self loop", "ODOMETRY 4 4 1 0 0 0.0001 0 0 4e-06 0 4e-06\n", 1},
      {"landmark before its pose", "LANDMARK 0 5 3 4 0.4 0 0.4\n" + odo01, 1},
      {"landmark on unknown pose", odo01 + "LANDMARK 7 5 3 4 0.4 0 0.4\n", 2},
      {"landmark id is a pose id", odo01 + odo12 + "LANDMARK 2 1 3 4 0.4 0 0.4\n", 3},
      {"pose id is a landmark id", odo01 + "LANDMARK 1 2 3 4 0.4 0 0.4\n" + odo12, 3},
      {"covariance not PD", odo01 + "ODOMETRY 1 2 1 0 0 0.0001 0.1 0 4e-06 0 4e-06\n", 2},
      {"negative variance", odo01 + "LANDMARK 1 5 3 4 -0.4 0 0.4\n", 2},
      {"singular sqrt information", "ODOMETRY 0 1 1 0 0 100 0 0 0 0 500\n", 1,
       io::NoiseFormat::SqrtInformation},
  };
  int k = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    const std::string name = "graph" + std::to_string(k++) + ".txt";
    writeFile(dir / name, c.text);
    io::VictoriaGraphOptions options;
    options.noise = c.noise;
    expectInputError([&] { io::loadVictoriaParkGraph(dir / name, options); }, name, c.line);
  }
  EXPECT_THROW(io::loadVictoriaParkGraph(dir / "missing.txt"), core::InputError);
}

/// A small but complete MRCLAM folder; tests overwrite single files to break it.
void writeSmallMrclam(const TempDir& dir) {
  const std::string header = "# h1\n# h2\n# h3\n# h4\n";
  writeFile(dir / "Barcodes.dat", header + "1 5\n2 14\n6 63\n7 81\n");
  writeFile(dir / "Landmark_Groundtruth.dat", header + "6 1.0 0.0 0.001 0.001\n7 0.0 2.0 0 0\n");
  writeFile(dir / "Robot1_Odometry.dat",
            header +
                "10.000 0.1 0.0\n"
                "10.500 0.1 0.2\n"
                "10.500 0.2 0.3\n"  // same time: replaces the row above
                "11.000 0.0 0.0\n");
  writeFile(dir / "Robot1_Measurement.dat", header +
                                                "9.000 63 1.0 0.0\n"     // before odometry: dropped
                                                "10.250 63 1.0 0.1\n"    // between rows: new pose
                                                "10.250 81 2.0 1.5\n"    // same time, same pose
                                                "10.500 14 1.5 0.2\n"    // a robot: dropped
                                                "10.500 81 2.0 1.4\n"    // at a row time
                                                "10.700 99 2.0 1.4\n"    // unknown barcode
                                                "12.000 63 1.0 0.0\n");  // after odometry: dropped
  writeFile(dir / "Robot1_Groundtruth.dat", header +
                                                "10.000 0.0 0.0 3.1\n"
                                                "11.000 1.0 -1.0 -3.1\n");
}

// --known-landmarks and --odometry-scale (docs/datasets.md): surveyed positions become KNOWN
// with the larger surveyed sigma (at least kMinKnownSigma), an unsurveyed subject is an input
// error, a scale multiplies the commanded odometry, and the fit recovers a known scale from
// another robot's Vicon without touching the robot's own.
TEST(MrclamLoader, KnownLandmarksAndOdometryScale) {
  TempDir dir;
  writeSmallMrclam(dir);
  io::MrclamOptions opt;
  opt.known_subjects = {6, 7};
  opt.v_scale = 2.0;
  opt.w_scale = 0.5;
  const core::Recording rec = io::loadMrclam(dir.path(), opt);
  ASSERT_EQ(rec.known.size(), 2u);
  EXPECT_EQ(rec.known.at(6).p, Eigen::Vector2d(1.0, 0.0));
  EXPECT_DOUBLE_EQ(rec.known.at(6).sigma, 0.001);
  EXPECT_DOUBLE_EQ(rec.known.at(7).sigma, io::kMinKnownSigma);  // surveyed as 0
  EXPECT_NEAR(rec.steps[2].control(0), 0.4, 1e-15);             // 2 x 0.2
  EXPECT_NEAR(rec.steps[2].control(1), 0.15, 1e-15);            // 0.5 x 0.3
  opt.known_subjects = {8};
  EXPECT_THROW(io::loadMrclam(dir.path(), opt), core::InputError);

  // Robot 2 drives 0.9 m/s and turns 0.09 rad/s while commanding 1 and 0.1.
  std::string odo = "# h\n", vicon = "# h\n";
  for (int i = 0; i <= 30; ++i) odo += std::to_string(i) + " 1.0 0.1\n";
  double x = 0, y = 0, th = 0;
  for (int i = 0; i <= 3000; ++i) {
    char line[128];
    std::snprintf(line, sizeof line, "%.3f %.12f %.12f %.12f\n", i * 0.01, x, y,
                  core::wrapAngle(th));
    vicon += line;
    x += 0.9 * 0.01 * std::cos(th + 0.5 * 0.0009);
    y += 0.9 * 0.01 * std::sin(th + 0.5 * 0.0009);
    th += 0.0009;
  }
  writeFile(dir / "Robot2_Odometry.dat", odo);
  writeFile(dir / "Robot2_Groundtruth.dat", vicon);
  const io::OdometryScale fit = io::fitOdometryScale(dir.path(), 1);
  EXPECT_EQ(fit.robots, std::vector<int>{2});
  EXPECT_EQ(fit.windows, 30);
  EXPECT_NEAR(fit.v_scale, 0.9, 2e-3);  // the chord of each 1 s arc is 0.9997 of it
  EXPECT_NEAR(fit.w_scale, 0.9, 1e-9);
  std::filesystem::remove(dir / "Robot2_Groundtruth.dat");
  EXPECT_THROW(io::fitOdometryScale(dir.path(), 1), core::InputError);  // no other Vicon
}

// START without Vicon (docs/datasets.md): with KNOWN landmarks the loader resects pose 0 from
// their first sightings; noise-free sightings from a robot that moves give it exactly, one
// KNOWN landmark is not enough, and kAuto keeps the Vicon start when there is one.
TEST(MrclamLoader, ResectsStartFromTheKnownLandmarks) {
  TempDir dir;
  writeSmallMrclam(dir);
  const core::Pose2 start(0.7, -0.4, 2.5);
  const Eigen::Vector2d l6(1.0, 0.0), l7(0.0, 2.0);
  // Odometry at 1 Hz: v 0.2 m/s, w 0.1 rad/s; exact sightings of 6 at t 10 and 7 at t 12.
  writeFile(dir / "Robot1_Odometry.dat",
            "# h\n10.000 0.2 0.1\n11.000 0.2 0.1\n12.000 0.2 0.1\n13.000 0.0 0.0\n");
  models::UnicycleModel motion;
  auto sighting = [](double t, int barcode, const core::Pose2& x, const Eigen::Vector2d& l) {
    const Eigen::Vector2d d = l - x.head<2>();
    char line[128];
    std::snprintf(line, sizeof line, "%.3f %d %.15f %.15f\n", t, barcode, d.norm(),
                  core::wrapAngle(std::atan2(d.y(), d.x()) - x(2)));
    return std::string(line);
  };
  core::Pose2 x = start;
  std::string meas = "# h\n" + sighting(10.0, 63, x, l6);
  for (int i = 0; i < 2; ++i) x = motion.propagate(x, (ControlVec(2) << 0.2, 0.1).finished(), 1.0);
  meas += sighting(12.0, 81, x, l7);
  writeFile(dir / "Robot1_Measurement.dat", meas);
  std::filesystem::remove(dir / "Robot1_Groundtruth.dat");
  io::MrclamOptions opt;
  opt.known_subjects = {6, 7};
  opt.resection_window_s = 0.0;
  io::MrclamReport report;
  const core::Recording rec = io::loadMrclam(dir.path(), opt, &report);
  EXPECT_EQ(report.start, "resection");
  EXPECT_EQ(report.resection.sightings, 2);
  EXPECT_EQ(report.resection.subjects, (std::vector<int>{6, 7}));
  EXPECT_DOUBLE_EQ(report.resection.window_s, 2.0);
  EXPECT_LT((rec.start - start).norm(), 1e-9);
  EXPECT_LT(report.resection.rms_m, 1e-9);
  EXPECT_DOUBLE_EQ(rec.start_cov(0, 0), opt.resected_sigma_xy * opt.resected_sigma_xy);
  EXPECT_DOUBLE_EQ(rec.start_cov(2, 2), opt.resected_sigma_phi * opt.resected_sigma_phi);

  opt.known_subjects = {6};  // one landmark leaves the rotation free
  EXPECT_THROW(io::loadMrclam(dir.path(), opt), core::InputError);
  opt.known_subjects = {};
  EXPECT_EQ(io::loadMrclam(dir.path(), opt, &report).start, core::Pose2::Zero());
  EXPECT_EQ(report.start, "origin");
  opt.start = io::MrclamOptions::Start::kVicon;
  EXPECT_THROW(io::loadMrclam(dir.path(), opt), core::InputError);  // no Vicon file
}

TEST(MrclamLoader, InsertsPosesAtMeasurementTimes) {
  TempDir dir;
  writeSmallMrclam(dir);
  io::MrclamReport report;
  const core::Recording rec = io::loadMrclam(dir.path(), {}, &report);
  ASSERT_EQ(rec.steps.size(), 4u);
  EXPECT_EQ(rec.steps[0].t, 10.0);
  EXPECT_EQ(rec.steps[1].t, 10.25);
  EXPECT_EQ(rec.steps[2].t, 10.5);
  EXPECT_EQ(rec.steps[3].t, 11.0);
  EXPECT_EQ(rec.steps[1].control, rec.steps[0].control);  // held over the inserted pose
  EXPECT_NEAR(rec.steps[2].control(0), 0.2, 1e-15);       // the later of two equal-time rows
  EXPECT_NEAR(rec.steps[2].control(1), 0.3, 1e-15);
  ASSERT_EQ(rec.steps[1].observations.size(), 2u);
  EXPECT_EQ(rec.steps[1].observations[0].landmark_id, 6);
  EXPECT_EQ(rec.steps[1].observations[1].landmark_id, 7);
  EXPECT_EQ(rec.steps[1].observations[1].line, 7);
  ASSERT_EQ(rec.steps[2].observations.size(), 1u);
  EXPECT_EQ(rec.steps[2].observations[0].z(1), 1.4);
  EXPECT_TRUE(rec.steps[0].observations.empty());
  EXPECT_EQ(report.odometry_rows, 4);
  EXPECT_EQ(report.odometry_rows_merged, 1);
  EXPECT_EQ(report.measurement_rows, 7);
  EXPECT_EQ(report.landmark_sightings, 3);
  EXPECT_EQ(report.robot_sightings_dropped, 1);
  EXPECT_EQ(report.unknown_barcodes_dropped, 1);
  EXPECT_EQ(report.outside_odometry_dropped, 2);
  EXPECT_EQ(report.measurement_poses_inserted, 1);
  EXPECT_EQ(rec.truth_landmarks.at(7), Eigen::Vector2d(0.0, 2.0));

  // Vicon interpolated linearly, the heading across the +-pi cut.
  ASSERT_TRUE(rec.hasTruth());
  EXPECT_NEAR(rec.truth[2](0), 0.5, 1e-12);
  EXPECT_NEAR(rec.truth[2](1), -0.5, 1e-12);
  EXPECT_NEAR(std::abs(rec.truth[2](2)), core::kPi, 1e-12);
  EXPECT_NEAR(rec.truth[1](2), 3.1 + 0.25 * (2 * core::kPi - 6.2), 1e-12);
  EXPECT_EQ(rec.start, rec.truth[0]);
  EXPECT_EQ(report.truth_steps_clamped, 0);
  // Q = q / dt with the interval to the next pose.
  EXPECT_NEAR(rec.steps[1].Q(0, 0), 1.5e-4 / 0.25, 1e-15);
  EXPECT_NEAR(rec.steps[2].Q(1, 1), 1.9e-3 / 0.5, 1e-15);

  // max_pose_gap splits long intervals; max_poses counts every pose.
  io::MrclamOptions options;
  options.max_pose_gap = 0.1;
  const core::Recording fine = io::loadMrclam(dir.path(), options, &report);
  EXPECT_EQ(fine.steps.size(), 12u);  // 0.25 s -> 3 pieces, 0.25 s -> 3, 0.5 s -> 5
  EXPECT_EQ(report.gap_poses_inserted, 8);
  options = {};
  options.max_poses = 2;
  const core::Recording two = io::loadMrclam(dir.path(), options);
  ASSERT_EQ(two.steps.size(), 2u);
  EXPECT_EQ(two.measurementCount(), 2u);

  // Without a ground-truth file the truth stays empty and the start is the origin.
  std::filesystem::remove(dir / "Robot1_Groundtruth.dat");
  const core::Recording no_truth = io::loadMrclam(dir.path());
  EXPECT_TRUE(no_truth.truth.empty());
  EXPECT_EQ(no_truth.start, core::Pose2::Zero());
}

TEST(MrclamLoader, MalformedInputsNameFileAndLine) {
  const std::string header = "# h1\n# h2\n# h3\n# h4\n";
  struct Case {
    const char* what;
    const char* file;
    std::string text;
    int line;
  };
  const std::vector<Case> cases = {
      {"empty odometry", "Robot1_Odometry.dat", "", 1},
      {"header-only odometry", "Robot1_Odometry.dat", header, 5},
      {"header-only measurements", "Robot1_Measurement.dat", header, 5},
      {"odometry field count", "Robot1_Odometry.dat", header + "10.0 0.1 0.0\n10.5 0.1\n", 6},
      {"measurement field count", "Robot1_Measurement.dat", header + "10.2 63 1.0 0.1 7\n", 5},
      {"NaN velocity", "Robot1_Odometry.dat", header + "10.0 NaN 0.0\n", 5},
      {"Inf time", "Robot1_Measurement.dat", header + "10.2 63 1.0 0.1\ninf 63 1.0 0.1\n", 6},
      {"NaN Vicon heading", "Robot1_Groundtruth.dat", header + "10.0 0 0 nan\n", 5},
      {"word in a number field", "Robot1_Odometry.dat", header + "10.0 fast 0.0\n", 5},
      {"decreasing odometry time", "Robot1_Odometry.dat",
       header + "10.0 0.1 0\n10.5 0.1 0\n10.4 0 0\n", 7},
      {"decreasing measurement time", "Robot1_Measurement.dat",
       header + "10.3 63 1.0 0.1\n10.2 63 1.0 0.1\n", 6},
      {"decreasing Vicon time", "Robot1_Groundtruth.dat", header + "10.0 0 0 0\n9.0 0 0 0\n", 6},
      {"fractional barcode", "Robot1_Measurement.dat", header + "10.2 6.3 1.0 0.1\n", 5},
      {"negative range", "Robot1_Measurement.dat", header + "10.2 63 -1.0 0.1\n", 5},
      {"bearing beyond pi", "Robot1_Measurement.dat", header + "10.2 63 1.0 3.5\n", 5},
      {"negative barcode", "Barcodes.dat", header + "1 5\n6 -63\n", 6},
      {"subject zero", "Barcodes.dat", header + "0 5\n", 5},
      {"duplicate barcode", "Barcodes.dat", header + "1 5\n6 5\n", 6},
      {"landmark that is a robot", "Landmark_Groundtruth.dat", header + "3 1 1 0 0\n", 5},
      {"duplicate landmark", "Landmark_Groundtruth.dat", header + "6 1 1 0 0\n6 2 2 0 0\n", 6},
      {"negative landmark sd", "Landmark_Groundtruth.dat", header + "6 1 1 -1 0\n", 5},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    TempDir dir;
    writeSmallMrclam(dir);
    writeFile(dir / c.file, c.text);
    expectInputError([&] { io::loadMrclam(dir.path()); }, c.file, c.line);
  }
  TempDir dir;
  writeSmallMrclam(dir);
  std::filesystem::remove(dir / "Robot1_Odometry.dat");
  EXPECT_THROW(io::loadMrclam(dir.path()), core::InputError);
  io::MrclamOptions options;
  options.robot = 6;
  EXPECT_THROW(io::loadMrclam(dir.path(), options), core::InputError);
}

TEST(VictoriaParkRawLoader, MaxScansAndAveraging) {
  TempDir dir;
  writeFile(dir / "vp_odometry.txt",
            "# time speed steering\n"
            "1.0 2.0 0.1\n"
            "1.1 4.0 -0.1\n"
            "1.3 0.0 0.0\n");
  writeFile(dir / "vp_laser_trees.txt",
            "0.9 0\n"
            "1.05 1 10.0 1.5707963267948966 0.3\n"
            "1.25 2 0.5 0.0 0.3 40.0 3.14 0.3\n"
            "1.5 1 5.0 2.0 2.0\n");
  writeFile(dir / "vp_gps.txt", "1.0 5.0 6.0\n");
  io::VictoriaRawOptions options;
  const io::VictoriaRawData data = io::loadVictoriaParkRaw(dir.path(), options);
  ASSERT_EQ(data.scans.size(), 4u);
  EXPECT_EQ(data.detectionCount(), 4u);
  EXPECT_NEAR(data.scans[1].detections[0].bearing, 0.0, 1e-15);
  EXPECT_EQ(data.scans[1].line, 2);
  const core::Recording rec = io::toRecording(data, options);
  ASSERT_EQ(rec.steps.size(), 4u);
  // [0.9, 1.05]: the first sample holds before the log starts.
  EXPECT_NEAR(rec.steps[0].control(0), 2.0, 1e-12);
  // [1.05, 1.25]: 0.05 s of (2, 0.1) and 0.15 s of (4, -0.1).
  EXPECT_NEAR(rec.steps[1].control(0), (2.0 * 0.05 + 4.0 * 0.15) / 0.2, 1e-12);
  EXPECT_NEAR(rec.steps[1].control(1), (0.1 * 0.05 - 0.1 * 0.15) / 0.2, 1e-12);
  // [1.25, 1.5]: 0.05 s of (4, -0.1), then the last sample holds.
  EXPECT_NEAR(rec.steps[2].control(0), 4.0 * 0.05 / 0.25, 1e-12);
  EXPECT_NEAR(rec.steps[3].control(0), 0.0, 1e-12);
  // Filters: 0.5 m (too near), 40 m (too far) and the 2 m "tree" are dropped.
  EXPECT_EQ(rec.measurementCount(), 1u);
  EXPECT_EQ(rec.steps[1].observations.size(), 1u);
  EXPECT_EQ(rec.start, core::Pose2(5.0, 6.0, 36.0 * core::kPi / 180.0));
  // Q scaled from the per-sample sigmas to the frame interval.
  EXPECT_NEAR(rec.steps[1].Q(1, 1), std::pow(2.0 * core::kPi / 180.0, 2) * 0.025 / 0.2, 1e-15);
  options.odometry_sample_period = 0;
  EXPECT_NEAR(io::toRecording(data, options).steps[1].Q(0, 0), 0.25, 1e-15);

  options.max_scans = 2;
  const io::VictoriaRawData two = io::loadVictoriaParkRaw(dir.path(), options);
  EXPECT_EQ(two.scans.size(), 2u);
  EXPECT_EQ(io::toRecording(two, options).steps.size(), 2u);
}

TEST(VictoriaParkRawLoader, MalformedInputsNameFileAndLine) {
  struct Case {
    const char* what;
    const char* file;
    std::string text;
    int line;
  };
  const std::string comments = "# one\n# two\n";
  const std::vector<Case> cases = {
      {"empty odometry", "vp_odometry.txt", "", 1},
      {"comment-only laser", "vp_laser_trees.txt", comments, 3},
      {"empty GPS", "vp_gps.txt", "", 1},
      {"odometry field count", "vp_odometry.txt", comments + "1.0 2.0\n", 3},
      {"laser triples missing", "vp_laser_trees.txt", comments + "1.0 2 10 1.5 0.3\n", 3},
      {"laser triples extra", "vp_laser_trees.txt", "1.0 1 10 1.5 0.3 4\n", 1},
      {"laser without n", "vp_laser_trees.txt", "1.0\n", 1},
      {"negative n", "vp_laser_trees.txt", "1.0 -1\n", 1},
      {"fractional n", "vp_laser_trees.txt", "1.0 1.5 10 1.5 0.3\n", 1},
      {"GPS field count", "vp_gps.txt", "1.0 2.0 3.0\n2.0 1.0 3.0 4.0\n", 2},
      {"NaN speed", "vp_odometry.txt", "1.0 nan 0.0\n", 1},
      {"Inf range", "vp_laser_trees.txt", "1.0 1 Inf 1.5 0.3\n", 1},
      {"NaN GPS", "vp_gps.txt", "1.0 -nan 3.0\n", 1},
      {"decreasing odometry time", "vp_odometry.txt", "1.0 0 0\n1.1 0 0\n1.05 0 0\n", 3},
      {"repeated laser time", "vp_laser_trees.txt", "1.0 0\n1.0 0\n", 2},
      {"decreasing GPS time", "vp_gps.txt", "2.0 0 0\n1.0 0 0\n", 2},
      {"steering beyond pi/2", "vp_odometry.txt", "1.0 0 1.6\n", 1},
      {"laser angle beyond pi", "vp_laser_trees.txt", "1.0 1 10 3.2 0.3\n", 1},
      {"zero range", "vp_laser_trees.txt", "1.0 1 0 1.5 0.3\n", 1},
      {"negative diameter", "vp_laser_trees.txt", "1.0 1 10 1.5 -0.3\n", 1},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    TempDir dir;
    writeFile(dir / "vp_odometry.txt", "1.0 0 0\n");
    writeFile(dir / "vp_laser_trees.txt", "1.0 0\n");
    writeFile(dir / "vp_gps.txt", "1.0 0 0\n");
    writeFile(dir / c.file, c.text);
    expectInputError([&] { io::loadVictoriaParkRaw(dir.path()); }, c.file, c.line);
  }
}
}  // namespace

}  // namespace ocslam
