// Dataset loaders (Victoria Park graph, Victoria Park raw, UTIAS MRCLAM): golden counts on the
// shipped files (read at run time from datasetsDir(); skipped when a folder is absent),
// truncation, and malformed inputs written to a temporary folder.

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
