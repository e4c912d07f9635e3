// Batch MAP (lib/ocslam/batch): exact recovery on noise-free recordings for every motion model,
// marginal covariances against linear propagation, the simulated indoor square against truth
// and the OC-EKF, the real Victoria Park graph (both linear solvers), the reference file
// (round trip, malformed files) and the ocslam-map app.
// This file holds the unit-tier cases (tests/README.md); the topic's other tiers are in
// map_app_test.cpp, map_dataset_test.cpp.

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "map_fixtures.h"
#include "ocslam/batch/map_problem.h"
#include "ocslam/core/angles.h"
#include "ocslam/core/input_error.h"
#include "ocslam/io/corner_log.h"
#include "ocslam/io/map_reference.h"
#include "ocslam/io/victoria_park_isam.h"
#include "ocslam/models/ackermann_model.h"
#include "ocslam/models/range_bearing_model.h"
#include "ocslam/models/relative_pose_model.h"
#include "ocslam/models/unicycle_model.h"
#include "ocslam/output/map_reference_writer.h"
#include "ocslam/replay/map_initial_guess.h"
#include "ocslam/sim/simulator.h"
#include "test_support.h"
namespace ocslam {
namespace {

std::vector<core::Pose2> posesOf(const batch::MapResult& r) {
  std::vector<core::Pose2> out;
  for (const batch::MapPose& p : r.poses) out.push_back(p.x);
  return out;
}

double landmarkRms(const core::Recording& rec, const std::map<int, Eigen::Vector2d>& map) {
  double sum = 0.0;
  for (const auto& [id, p] : map) sum += (rec.truth_landmarks.at(id) - p).squaredNorm();
  return std::sqrt(sum / map.size());
}

// ---------------------------------------------------------------------------------------------
// Noise-free recordings built by hand: the MAP from a perturbed guess must return the truth.

enum class Motion { kUnicycle, kRelativePose, kAckermann };

struct SyntheticCase {
  Motion motion;
  bool cartesian;
  const char* name;
};

/// Drives a curve that turns through +-pi several times among a grid of landmarks; every
/// landmark within 6 m gives an exact measurement. START's prior is tiny, so pose 0 is fixed.
core::Recording noiseFreeRecording(const SyntheticCase& c, int steps = 60) {
  core::Recording rec;
  rec.source = c.name;
  ControlVec o;
  ControlCov Q;
  double dt = 1.0;
  switch (c.motion) {
    case Motion::kUnicycle:
      rec.motion = std::make_shared<models::UnicycleModel>();
      o = Eigen::Vector2d(1.0, 0.3);
      Q = Eigen::Vector2d(0.02 * 0.02, 0.01 * 0.01).asDiagonal();
      break;
    case Motion::kRelativePose:
      rec.motion = std::make_shared<models::RelativePoseModel>();
      o = Eigen::Vector3d(0.8, 0.1, 0.25);
      Q = Eigen::Vector3d(0.02 * 0.02, 0.01 * 0.01, 0.005 * 0.005).asDiagonal();
      break;
    case Motion::kAckermann:
      rec.motion = std::make_shared<models::AckermannModel>();
      o = Eigen::Vector2d(2.0, 0.5);
      Q = Eigen::Vector2d(0.05 * 0.05, 0.01 * 0.01).asDiagonal();
      dt = 0.5;
      break;
  }
  MeasCov R(2, 2);
  if (c.cartesian) {
    rec.measurement = std::make_shared<models::CartesianModel>();
    R << 0.05 * 0.05, 0.0, 0.0, 0.04 * 0.04;
  } else {
    rec.measurement = std::make_shared<models::RangeBearingModel>();
    R << 0.05 * 0.05, 0.0, 0.0, 0.01 * 0.01;
  }
  rec.start = core::Pose2(1.0, -2.0, 3.0);
  rec.start_cov = 1e-12 * Eigen::Matrix3d::Identity();
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j) rec.truth_landmarks[(i + 3) * 7 + (j + 3)] = {2.5 * i, 2.5 * j};

  core::Pose2 x = rec.start;
  for (int k = 0; k < steps; ++k) {
    core::Step s;
    s.t = k * dt;
    s.control = o;
    s.Q = Q;
    for (const auto& [id, p] : rec.truth_landmarks)
      if ((p - x.head<2>()).norm() < 6.0)
        s.observations.push_back({id, rec.measurement->predict(x, p), R, 0});
    rec.steps.push_back(s);
    rec.truth.push_back(x);
    x = rec.motion->propagate(x, o, dt);
  }
  return rec;
}

/// The truth moved by up to 5 cm / 0.03 rad per pose and 10 cm per landmark.
batch::MapInitialGuess perturbedTruth(const core::Recording& rec, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  batch::MapInitialGuess g;
  for (const core::Pose2& x : rec.truth)
    g.poses.push_back(x + core::Pose2(0.05 * u(rng), 0.05 * u(rng), 0.03 * u(rng)));
  for (const auto& [id, p] : rec.truth_landmarks)
    g.landmarks[id] = p + Eigen::Vector2d(0.1 * u(rng), 0.1 * u(rng));
  return g;
}

class NoiseFreeMap : public ::testing::TestWithParam<SyntheticCase> {};

TEST_P(NoiseFreeMap, RecoversTheTruthFromAPerturbedGuess) {
  const core::Recording rec = noiseFreeRecording(GetParam());
  const batch::MapResult r = batch::solveMap(rec, perturbedTruth(rec, 3), batch::MapOptions{});
  ASSERT_TRUE(r.summary.usable) << r.summary.full_report;
  EXPECT_TRUE(r.summary.converged) << r.summary.brief_report;
  EXPECT_TRUE(r.summary.first_pose_fixed);
  EXPECT_EQ(r.summary.odometry_factors, static_cast<int>(rec.steps.size()) - 1);
  EXPECT_EQ(r.summary.measurement_factors, static_cast<int>(rec.measurementCount()));
  EXPECT_LT(r.summary.final_cost, 1e-12);
  ASSERT_EQ(r.poses.size(), rec.steps.size());
  for (std::size_t k = 0; k < rec.steps.size(); ++k) {
    EXPECT_EQ(r.poses[k].t, rec.steps[k].t);
    EXPECT_NEAR(r.poses[k].x(0), rec.truth[k](0), 1e-6) << "pose " << k;
    EXPECT_NEAR(r.poses[k].x(1), rec.truth[k](1), 1e-6) << "pose " << k;
    EXPECT_NEAR(core::wrapAngle(r.poses[k].x(2) - rec.truth[k](2)), 0.0, 1e-6) << "pose " << k;
    EXPECT_GT(r.poses[k].x(2), -core::kPi);
    EXPECT_LE(r.poses[k].x(2), core::kPi);
  }
  for (const auto& [id, p] : r.landmarks)
    EXPECT_NEAR((p - rec.truth_landmarks.at(id)).norm(), 0.0, 1e-6) << "landmark " << id;
}

INSTANTIATE_TEST_SUITE_P(
    EveryMotionModel, NoiseFreeMap,
    ::testing::Values(SyntheticCase{Motion::kUnicycle, false, "unicycle_range_bearing"},
                      SyntheticCase{Motion::kRelativePose, true, "relative_pose_cartesian"},
                      SyntheticCase{Motion::kRelativePose, false, "relative_pose_range_bearing"},
                      SyntheticCase{Motion::kAckermann, false, "ackermann_range_bearing"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(MapProblem, DeadReckoningGuessIntegratesTheControls) {
  const core::Recording rec = noiseFreeRecording({Motion::kAckermann, false, "dr"}, 20);
  const batch::MapInitialGuess g = batch::deadReckoningGuess(rec);
  ASSERT_EQ(g.poses.size(), rec.steps.size());
  EXPECT_TRUE(g.landmarks.empty());
  for (std::size_t k = 0; k < g.poses.size(); ++k)
    EXPECT_LT((g.poses[k] - rec.truth[k]).norm(), 1e-12) << k;
}

TEST(MapProblem, StartPriorGaugeWhenStartIsUncertain) {
  core::Recording rec = noiseFreeRecording({Motion::kRelativePose, true, "prior"}, 30);
  rec.start_cov = Eigen::Vector3d(0.1, 0.1, 0.01).asDiagonal();
  const batch::MapResult r = batch::solveMap(rec, perturbedTruth(rec, 5), batch::MapOptions{});
  EXPECT_FALSE(r.summary.first_pose_fixed);
  ASSERT_TRUE(r.summary.converged);
  // The zero-noise data agree with START, so the prior leaves the truth the optimum.
  EXPECT_LT(positionRms(rec.truth, posesOf(r)), 1e-6);
  // 3 more residuals (the prior) and 3 more free variables (pose 0) than with pose 0 fixed.
  batch::MapOptions fixed;
  fixed.gauge = batch::Gauge::kFixFirstPose;
  const batch::MapResult f = batch::solveMap(rec, perturbedTruth(rec, 5), fixed);
  EXPECT_EQ(r.summary.residuals, f.summary.residuals + 3);
  EXPECT_EQ(r.summary.free_variables, f.summary.free_variables + 3);
}

TEST(MapProblem, RejectsWhatItCannotSolve) {
  core::Recording rec = noiseFreeRecording({Motion::kUnicycle, false, "bad"}, 10);
  batch::MapInitialGuess g = batch::deadReckoningGuess(rec);
  g.poses.pop_back();
  EXPECT_THROW(batch::solveMap(rec, g, {}), std::invalid_argument);
  rec.measurement = std::make_shared<models::BearingOnlyModel>();
  EXPECT_THROW(batch::solveMap(rec, batch::deadReckoningGuess(rec), {}), std::invalid_argument);
  batch::MapOptions o;
  o.init_estimator = "no-such-filter";
  EXPECT_THROW(
      replay::solveMapFromGuesses(noiseFreeRecording({Motion::kUnicycle, false, "x"}, 5), o),
      std::invalid_argument);
}

TEST(MapProblem, UnusableFilterGuessFallsBackOrFails) {
  // A control covariance of 1e250 at one step overflows the filters' covariance (the MAP's
  // odometry factor there just carries no information), so both filter guesses fail their
  // health check and dead reckoning is solved from.
  core::Recording rec = noiseFreeRecording({Motion::kUnicycle, false, "overflow"}, 30);
  rec.steps[5].Q *= 1e250;
  const batch::MapInitialGuess ekf = replay::filterInitialGuess(rec, "oc-ekf");
  EXPECT_NE(ekf.problem.find("health check at step"), std::string::npos) << ekf.problem;
  EXPECT_EQ(batch::initialGuessProblem(ekf), ekf.problem);

  const batch::MapResult r = replay::solveMapFromGuesses(rec, batch::MapOptions{});
  EXPECT_EQ(r.summary.init, "dead-reckoning");
  ASSERT_EQ(r.summary.init_rejected.size(), 2u);
  EXPECT_EQ(r.summary.init_rejected[0].rfind("oc-ekf: ", 0), 0u) << r.summary.init_rejected[0];
  EXPECT_EQ(r.summary.init_rejected[1].rfind("oc-ukf: ", 0), 0u) << r.summary.init_rejected[1];
  ASSERT_TRUE(r.summary.usable);
  for (std::size_t k = 0; k < r.poses.size(); ++k)
    EXPECT_LT((r.poses[k].x.head<2>() - rec.truth[k].head<2>()).norm(), 1e-6) << k;

  batch::MapOptions no_fallback;
  no_fallback.init_fallbacks.clear();
  EXPECT_THROW(replay::solveMapFromGuesses(rec, no_fallback), batch::InitialGuessError);
  no_fallback.init_fallbacks = {"no-such-guess"};
  EXPECT_THROW(replay::solveMapFromGuesses(rec, no_fallback), std::invalid_argument);

  // A guess with a non-finite value is refused by the solve itself.
  batch::MapInitialGuess g = batch::deadReckoningGuess(rec);
  g.poses[7](2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(batch::initialGuessProblem(g), "pose 7 is not finite");
  EXPECT_THROW(batch::solveMap(rec, g, {}), std::invalid_argument);
}

TEST(MapProblem, SolverNames) {
  // The CLI spellings, written out from docs/map.md (--solver sparse-normal-cholesky|sparse-schur),
  // each way: a name round trip alone would pass with any pair of spellings.
  EXPECT_EQ(batch::linearSolverFromName("sparse-schur"), batch::LinearSolver::kSparseSchur);
  EXPECT_EQ(batch::linearSolverFromName("sparse-normal-cholesky"),
            batch::LinearSolver::kSparseNormalCholesky);
  EXPECT_STREQ(batch::linearSolverName(batch::LinearSolver::kSparseSchur), "sparse-schur");
  EXPECT_STREQ(batch::linearSolverName(batch::LinearSolver::kSparseNormalCholesky),
               "sparse-normal-cholesky");
  // The default is the normal-equations Cholesky (docs/map.md); the summary names the solver
  // used, and both reach the same (here exact) solution.
  EXPECT_EQ(batch::MapOptions{}.solver, batch::LinearSolver::kSparseNormalCholesky);
  const core::Recording rec = noiseFreeRecording({Motion::kUnicycle, false, "names"}, 10);
  for (const auto& [solver, name] :
       {std::pair{batch::LinearSolver::kSparseNormalCholesky, "sparse-normal-cholesky"},
        std::pair{batch::LinearSolver::kSparseSchur, "sparse-schur"}}) {
    batch::MapOptions o;
    o.solver = solver;
    const batch::MapResult r = batch::solveMap(rec, batch::deadReckoningGuess(rec), o);
    EXPECT_EQ(r.summary.solver, name);
    ASSERT_EQ(r.poses.size(), rec.truth.size()) << name;
    for (std::size_t k = 0; k < r.poses.size(); ++k)
      EXPECT_LT((r.poses[k].x.head<2>() - rec.truth[k].head<2>()).norm(), 1e-6) << name << k;
  }
  // Only the exact spellings.
  for (const char* bad : {"dense-qr", "", "Sparse-Schur", "sparse_schur", "sparse-schur ",
                          "sparse-normal", "cholesky"})
    EXPECT_FALSE(batch::linearSolverFromName(bad)) << "'" << bad << "'";
}

/// With no landmarks and no loop the MAP is dead reckoning, and its marginals are those of
/// linear propagation at the solution: P' = Phi P Phi^T + G Q G^T from P_0 = 0 (pose 0 fixed).
TEST(MapCovariance, OpenChainMatchesLinearPropagation) {
  for (const Motion m : {Motion::kRelativePose, Motion::kUnicycle}) {
    core::Recording rec = noiseFreeRecording({m, true, "chain"}, 25);
    for (core::Step& s : rec.steps) s.observations.clear();
    batch::MapOptions o;
    o.compute_covariance = true;
    const batch::MapResult r = batch::solveMap(rec, batch::deadReckoningGuess(rec), o);
    ASSERT_TRUE(r.has_covariance);
    ASSERT_EQ(r.pose_covariances.size(), rec.steps.size());
    EXPECT_TRUE(r.pose_covariances[0].isZero());
    Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
    for (std::size_t k = 1; k < rec.steps.size(); ++k) {
      const core::Step& s = rec.steps[k - 1];
      const double dt = rec.steps[k].t - s.t;
      const Eigen::Matrix3d Phi =
          core::MotionModel::robotJacobian(rec.truth[k - 1].head<2>(), rec.truth[k].head<2>());
      const ControlJac G = rec.motion->noiseJacobian(rec.truth[k - 1](2), s.control, dt);
      P = Phi * P * Phi.transpose() + G * s.Q * G.transpose();
      const Eigen::Matrix3d& C = r.pose_covariances[k];
      EXPECT_LT((C - P).norm(), 1e-6 * P.norm()) << "pose " << k << "\n" << C << "\nvs\n" << P;
      EXPECT_LT((C - C.transpose()).norm(), 1e-12 * C.norm());
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The simulated indoor square (two loops instead of eleven, to keep the test short).

TEST(MapSimulatedIndoor, LandsCloserToTheTruthThanTheOcEkf) {
  sim::IndoorScenario sc;
  sc.loops = 2;
  const core::Recording rec = sim::simulate(sc, 11);
  ASSERT_TRUE(rec.hasTruth());
  const batch::MapInitialGuess filter = replay::filterInitialGuess(rec, "oc-ekf");
  batch::MapOptions o;
  o.compute_covariance = true;
  const batch::MapResult r = batch::solveMap(rec, filter, o);
  ASSERT_TRUE(r.summary.usable) << r.summary.full_report;
  EXPECT_TRUE(r.summary.converged) << r.summary.brief_report;
  EXPECT_FALSE(r.summary.first_pose_fixed);  // START's 1 mm is a real prior
  EXPECT_GT(r.summary.stages.size(), 1u);    // the unicycle's lateral continuation
  EXPECT_EQ(r.summary.known_priors, 20);
  EXPECT_NEAR(r.summary.normalizedChi2(), 1.0, 0.15);

  const double map_rms = positionRms(rec.truth, posesOf(r));
  const double filter_rms = positionRms(rec.truth, filter.poses);
  EXPECT_LT(map_rms, 0.03);
  EXPECT_LT(map_rms, 0.5 * filter_rms) << "MAP " << map_rms << " m, OC-EKF " << filter_rms;
  EXPECT_LT(landmarkRms(rec, r.landmarks), landmarkRms(rec, filter.landmarks));

  // The unicycle moves only forward: the solution keeps the lateral constraint to ~1e-6 m.
  for (std::size_t k = 0; k + 1 < r.poses.size(); ++k) {
    const Eigen::Vector2d d = core::rotation(r.poses[k].x(2)).transpose() *
                              (r.poses[k + 1].x.head<2>() - r.poses[k].x.head<2>());
    ASSERT_LT(std::abs(d.y()), 1e-5) << "step " << k;
  }
  // Consistency: the truth's landmark errors are of the size of the marginal covariances.
  double nees = 0.0;
  for (const auto& [id, p] : r.landmarks) {
    const Eigen::Vector2d e = rec.truth_landmarks.at(id) - p;
    nees += e.dot(r.landmark_covariances.at(id).inverse() * e);
  }
  EXPECT_LT(nees / r.landmarks.size(), 3.0);
}

// ---------------------------------------------------------------------------------------------
// The reference file.

batch::MapResult smallResultWithCovariance() {
  const core::Recording rec = noiseFreeRecording({Motion::kUnicycle, false, "ref"}, 15);
  batch::MapOptions o;
  o.compute_covariance = true;
  batch::MapResult r = batch::solveMap(rec, perturbedTruth(rec, 9), o);
  // Numbers that need all 17 digits.
  r.poses[1].x(0) = 0.1 + 0.2;
  r.poses[2].t = 1.0 / 3.0 + 1.0;
  r.landmarks.begin()->second.x() = -std::nextafter(1e-300, 1.0);
  r.poses[3].x(2) = core::kPi;
  return r;
}

TEST(MapReference, RoundTripIsBitIdentical) {
  TempDir dir;
  const batch::MapResult r = smallResultWithCovariance();
  ASSERT_TRUE(r.has_covariance);
  output::writeMapReference(r, dir / "map.ref");
  const io::MapReference loaded = io::loadMapReference(dir / "map.ref");
  const io::MapReference expected = output::toMapReference(r);
  ASSERT_EQ(loaded.poses.size(), r.poses.size());
  for (std::size_t k = 0; k < r.poses.size(); ++k) {
    EXPECT_EQ(loaded.poses[k].t, r.poses[k].t);
    EXPECT_EQ(loaded.poses[k].x, r.poses[k].x) << k;
    ASSERT_TRUE(loaded.poses[k].cov.has_value());
    EXPECT_EQ(*loaded.poses[k].cov, r.pose_covariances[k]) << k;
  }
  ASSERT_EQ(loaded.landmarks.size(), r.landmarks.size());
  for (const auto& [id, p] : r.landmarks) {
    ASSERT_TRUE(loaded.landmarks.count(id));
    EXPECT_EQ(loaded.landmarks.at(id).p, p);
    EXPECT_EQ(*loaded.landmarks.at(id).cov, r.landmark_covariances.at(id));
  }
  // Writing what was loaded gives the same records again.
  EXPECT_EQ(output::mapReferenceText(loaded), output::mapReferenceText(expected));
  EXPECT_EQ(testing::readFile(dir / "map.ref").rfind(io::kMapReferenceFormatLine, 0), 0u);
}

TEST(MapReference, WithoutCovariancesHasNoCovRecords) {
  TempDir dir;
  batch::MapResult r = smallResultWithCovariance();
  r.has_covariance = false;
  output::writeMapReference(r, dir / "map.ref");
  const std::string text = testing::readFile(dir / "map.ref");
  EXPECT_NE(text.find("\nPOSE "), std::string::npos);
  EXPECT_EQ(text.find("\nPOSE_COV "), std::string::npos);
  EXPECT_EQ(text.find("\nLANDMARK_COV "), std::string::npos);
  const io::MapReference loaded = io::loadMapReference(dir / "map.ref");
  EXPECT_FALSE(loaded.poses[0].cov.has_value());
  EXPECT_FALSE(loaded.landmarks.begin()->second.cov.has_value());
}

struct Malformed {
  const char* name;
  const char* text;
  int line;
  const char* says;
};

class MalformedReference : public ::testing::TestWithParam<Malformed> {};

TEST_P(MalformedReference, IsAnInputErrorAtItsLine) {
  TempDir dir;
  const std::string path = dir / "bad.ref";
  testing::writeFile(path, GetParam().text);
  try {
    io::loadMapReference(path);
    FAIL() << "no error for " << GetParam().name;
  } catch (const core::InputError& e) {
    const std::string prefix = path + ":" + std::to_string(GetParam().line) + ": expected";
    EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find(GetParam().says), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), GetParam().line);
  }
}

#define REF_HEAD "FORMAT ocslam-reference 1\n# comment\n"
INSTANTIATE_TEST_SUITE_P(
    Cases, MalformedReference,
    ::testing::Values(
        Malformed{"empty", "", 1, "FORMAT ocslam-reference 1"},
        Malformed{"only_comments", "# a\n\n# b\n", 4, "FORMAT ocslam-reference 1"},
        Malformed{"wrong_version", "FORMAT ocslam-reference 2\nPOSE 0 0 0 0\n", 1, "FORMAT"},
        Malformed{"no_format", "POSE 0 0 0 0\n", 1, "FORMAT"},
        Malformed{"no_pose", REF_HEAD "LANDMARK 1 0 0\n", 4, "at least one POSE"},
        Malformed{"pose_fields", REF_HEAD "POSE 0 1 2\n", 3, "5 fields"},
        Malformed{"pose_nan", REF_HEAD "POSE 0 1 2 nan\n", 3, "phi"},
        Malformed{"pose_garbage", REF_HEAD "POSE 0 1x 2 0\n", 3, "x (field 3)"},
        Malformed{"phi_range", REF_HEAD "POSE 0 1 2 3.5\n", 3, "[-pi, pi]"},
        Malformed{"time_order", REF_HEAD "POSE 1 0 0 0\nPOSE 0.5 0 0 0\n", 4, "step order"},
        Malformed{"unknown_tag", REF_HEAD "POSE 0 0 0 0\nPOINT 1 2\n", 4, "POSE, POSE_COV"},
        Malformed{"second_format", REF_HEAD "FORMAT ocslam-reference 1\n", 3, "POSE, POSE_COV"},
        Malformed{"cov_orphan", REF_HEAD "POSE_COV 0 1 0 0 1 0 1\n", 3, "right after"},
        Malformed{"cov_other_t", REF_HEAD "POSE 0 0 0 0\nPOSE_COV 1 1 0 0 1 0 1\n", 4, "same t"},
        Malformed{"cov_twice",
                  REF_HEAD "POSE 0 0 0 0\nPOSE_COV 0 1 0 0 1 0 1\n"
                           "POSE_COV 0 1 0 0 1 0 1\n",
                  5, "right after"},
        Malformed{"cov_negative", REF_HEAD "POSE 0 0 0 0\nPOSE_COV 0 1 0 0 -1 0 1\n", 4, "c_yy"},
        Malformed{"cov_fields", REF_HEAD "POSE 0 0 0 0\nPOSE_COV 0 1 0 0 1 0\n", 4, "8 fields"},
        Malformed{"landmark_id", REF_HEAD "POSE 0 0 0 0\nLANDMARK -1 0 0\n", 4, "landmark id"},
        Malformed{"landmark_twice", REF_HEAD "POSE 0 0 0 0\nLANDMARK 3 0 0\nLANDMARK 3 1 1\n", 5,
                  "once"},
        Malformed{"landmark_cov_other",
                  REF_HEAD "POSE 0 0 0 0\nLANDMARK 3 0 0\n"
                           "LANDMARK_COV 4 1 0 1\n",
                  5, "same id"},
        Malformed{"landmark_cov_fields",
                  REF_HEAD "POSE 0 0 0 0\nLANDMARK 3 0 0\n"
                           "LANDMARK_COV 3 1 0\n",
                  5, "5 fields"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(MapReference, AcceptsCommentsBlankLinesAndCrlf) {
  TempDir dir;
  testing::writeFile(dir / "ok.ref",
                     "# header comment\r\n\r\nFORMAT ocslam-reference 1 # trailing\r\n"
                     "POSE 0 1 2 -3.141592653589793\r\nPOSE_COV 0 1 0.5 0 2 0 3\r\n"
                     "LANDMARK 7 -1 1e3\r\nLANDMARK_COV 7 4 0 5\r\nPOSE 0 1 2 3\r\n");
  const io::MapReference r = io::loadMapReference(dir / "ok.ref");
  ASSERT_EQ(r.poses.size(), 2u);
  EXPECT_EQ(r.poses[0].x, core::Pose2(1, 2, -3.141592653589793));
  EXPECT_EQ((*r.poses[0].cov)(1, 0), 0.5);
  EXPECT_EQ((*r.poses[0].cov)(2, 2), 3.0);
  EXPECT_FALSE(r.poses[1].cov.has_value());
  EXPECT_EQ(r.landmarks.at(7).p, Eigen::Vector2d(-1, 1000));
  EXPECT_EQ((*r.landmarks.at(7).cov)(1, 1), 5.0);
}
}  // namespace

}  // namespace ocslam
