// Bearing-only SLAM (Section VII-B, Table II): the bearing-only model's Jacobians, the delayed
// initialiser's triangulation and parallax rule, and every estimator on bearing-only
// recordings of the Table II scenario (finite PSD covariance, zero-noise truth, the OC
// variants' 3-dim nullspace, a short Monte-Carlo consistency ranking), and its low-noise
// variant (the turn rate's own noise, in the simulator and in every filter's Q).
// This file holds the unit-tier cases (tests/README.md); the topic's other tiers are in
// bearing_only_app_test.cpp.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <nlohmann/json.hpp>

#include "bearing_only_fixtures.h"
#include "linearization_points.h"
#include "ocslam/app/montecarlo_command.h"
#include "ocslam/core/angles.h"
#include "ocslam/estimators/constant_size_ukf.h"
#include "ocslam/estimators/delayed_initializer.h"
#include "ocslam/estimators/ekf.h"
#include "ocslam/eval/observability.h"
#include "ocslam/models/range_bearing_model.h"
#include "ocslam/models/unicycle_model.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/replay/evaluation.h"
#include "ocslam/replay/monte_carlo.h"
#include "ocslam/replay/replay_engine.h"
#include "ocslam/sim/simulator.h"
#include "test_support.h"
namespace ocslam {
namespace {

// ---- model ---------------------------------------------------------------------------------

TEST(BearingOnlyModel, JacobiansMatchCentralDifferences) {
  const models::BearingOnlyModel model;
  EXPECT_EQ(model.dim(), 1);
  EXPECT_TRUE(model.isAngle(0));
  EXPECT_FALSE(model.invertible());
  EXPECT_THROW(model.toRelative(MeasVec::Constant(1, 0.3)), std::logic_error);
  const double h = 1e-6;
  for (const core::Pose2& x :
       {core::Pose2(0.3, -1.2, 0.7), core::Pose2(-2.0, 4.0, -2.9), core::Pose2(1.0, 1.0, 3.1)}) {
    for (const Eigen::Vector2d& p : {Eigen::Vector2d(2.5, 0.4), Eigen::Vector2d(-3.0, 3.5)}) {
      // grad h(r) against differences of h(r)
      const Eigen::Vector2d r = core::rotation(x(2)).transpose() * (p - x.head<2>());
      const MeasJacRel G = model.jacobianRelative(r);
      for (int j = 0; j < 2; ++j) {
        Eigen::Vector2d d = Eigen::Vector2d::Zero();
        d(j) = h;
        const double num =
            core::wrapAngle(model.fromRelative(r + d)(0) - model.fromRelative(r - d)(0)) / (2 * h);
        EXPECT_NEAR(G(0, j), num, 1e-7);
      }
      // H_R, H_L on (x_R, p_L) against differences of predict
      MeasJacRobot H_R;
      MeasJacLandmark H_L;
      model.jacobians(x(2), p - x.head<2>(), &H_R, &H_L);
      ASSERT_EQ(H_R.rows(), 1);
      for (int j = 0; j < 3; ++j) {
        core::Pose2 d = core::Pose2::Zero();
        d(j) = h;
        const double num =
            model.difference(model.predict(x + d, p), model.predict(x - d, p))(0) / (2 * h);
        EXPECT_NEAR(H_R(0, j), num, 1e-7) << "H_R column " << j;
      }
      for (int j = 0; j < 2; ++j) {
        Eigen::Vector2d d = Eigen::Vector2d::Zero();
        d(j) = h;
        const double num =
            model.difference(model.predict(x, p + d), model.predict(x, p - d))(0) / (2 * h);
        EXPECT_NEAR(H_L(0, j), num, 1e-7) << "H_L column " << j;
      }
      // The bearing of a rigid motion of the scene is unchanged: H N = 0 for the true nullspace.
      Eigen::Matrix<double, 5, 3> N = Eigen::Matrix<double, 5, 3>::Zero();
      N.block<2, 2>(0, 0).setIdentity();
      N.block<2, 1>(0, 2) = core::perp(x.head<2>());
      N(2, 2) = 1.0;
      N.block<2, 2>(3, 0).setIdentity();
      N.block<2, 1>(3, 2) = core::perp(p);
      Eigen::Matrix<double, 1, 5> H;
      H << H_R, H_L;
      EXPECT_LT((H * N).cwiseAbs().maxCoeff(), 1e-12);
    }
  }
}

// ---- triangulation and the parallax rule --------------------------------------------------

TEST(DelayedInitialization, TriangulationIsExactAndItsCovarianceIsFirstOrder) {
  const Eigen::Vector2d p_L(3.0, 2.0);  // in the anchor frame
  const core::Pose2 T(1.2, -0.3, 0.4);  // current pose in the anchor frame
  const double z_a = std::atan2(p_L.y(), p_L.x());
  const Eigen::Vector2d r = core::rotation(T(2)).transpose() * (p_L - T.head<2>());
  const double z_c = std::atan2(r.y(), r.x());
  Eigen::Matrix3d S;
  S << 4e-4, 1e-4, 2e-5, 1e-4, 3e-4, -1e-5, 2e-5, -1e-5, 9e-4;
  const double var_a = 1.2e-3, var_c = 0.8e-3;
  const Triangulation tri = estimators::triangulate(z_a, var_a, T, S, z_c, var_c);
  ASSERT_TRUE(tri.valid);
  EXPECT_NEAR(tri.rho, r.norm(), 1e-12);
  EXPECT_NEAR(tri.anchor_depth, p_L.norm(), 1e-12);
  EXPECT_NEAR(tri.parallax, core::wrapAngle(T(2) + z_c - z_a), 1e-15);
  // R' = J C J^T with J of (rho, z_c) by central differences over (t, psi, z_a, z_c).
  auto rho = [&](const Eigen::Matrix<double, 5, 1>& u) {
    return estimators::triangulate(u(3), var_a, core::Pose2(u.head<3>()), S, u(4), var_c).rho;
  };
  Eigen::Matrix<double, 5, 1> u0;
  u0 << T, z_a, z_c;
  Eigen::Matrix<double, 2, 5> J = Eigen::Matrix<double, 2, 5>::Zero();
  for (int j = 0; j < 5; ++j) {
    Eigen::Matrix<double, 5, 1> d = Eigen::Matrix<double, 5, 1>::Zero();
    d(j) = 1e-6;
    J(0, j) = (rho(u0 + d) - rho(u0 - d)) / 2e-6;
  }
  J(1, 4) = 1.0;
  Eigen::Matrix<double, 5, 5> C = Eigen::Matrix<double, 5, 5>::Zero();
  C.topLeftCorner<3, 3>() = S;
  C(3, 3) = var_a;
  C(4, 4) = var_c;
  const Eigen::Matrix2d R = J * C * J.transpose();
  EXPECT_LT((tri.R - R).cwiseAbs().maxCoeff(), 1e-8 * R.cwiseAbs().maxCoeff());
  // Rays that meet behind a camera are no triangulation.
  EXPECT_FALSE(estimators::triangulate(z_a + core::kPi, var_a, T, S, z_c, var_c).valid);
}

core::Observation bearing(int id, double b, double sb) {
  core::Observation o;
  o.landmark_id = id;
  o.z = MeasVec::Constant(1, b);
  o.R = MeasCov::Constant(1, 1, sb * sb);
  return o;
}

// The robot drives straight past a landmark with exact odometry and bearings; the initialiser
// defers until the parallax test passes and then gives the true range and bearing.
TEST(DelayedInitialization, WaitsForParallaxThenGivesTheTrueRange) {
  const models::UnicycleModel motion;
  DelayedInitOptions opt;
  opt.min_parallax = 0.1;
  opt.max_relative_range_sigma = 0.05;
  DelayedInitializer init(opt);
  init.reset();
  const Eigen::Vector2d p_L(6.0, 3.0);
  const double sb = 0.01;
  ControlVec o(2);
  o << 0.5, 0.0;
  const ControlCov Q = Eigen::Vector2d(1e-6, 1e-6).asDiagonal();
  core::Pose2 x = core::Pose2::Zero();
  int accepted_at = -1;
  core::Observation synthetic;
  for (int k = 0; k < 30 && accepted_at < 0; ++k) {
    if (k > 0) {
      init.propagate(motion, o, Q, 1.0);
      x = motion.propagate(x, o, 1.0);
    }
    const Eigen::Vector2d d = p_L - x.head<2>();
    const double z = core::wrapAngle(std::atan2(d.y(), d.x()) - x(2));
    const double z0 = std::atan2(p_L.y(), p_L.x());
    const bool ok = init.offer(bearing(7, z, sb), &synthetic);
    // the rule: accept exactly when parallax and relative range sigma pass
    const double parallax = std::abs(core::wrapAngle(x(2) + z - z0));
    if (ok) {
      accepted_at = k;
      EXPECT_GE(parallax, opt.min_parallax);
      EXPECT_LE(std::sqrt(synthetic.R(0, 0)), opt.max_relative_range_sigma * d.norm() * 1.0001);
    } else {
      EXPECT_EQ(init.pending(), 1) << k;
    }
  }
  ASSERT_GT(accepted_at, 1);
  EXPECT_EQ(init.pending(), 0);
  EXPECT_EQ(synthetic.landmark_id, 7);
  ASSERT_EQ(synthetic.z.size(), 2);
  const Eigen::Vector2d d = p_L - x.head<2>();
  EXPECT_NEAR(synthetic.z(0), d.norm(), 1e-9);
  EXPECT_NEAR(synthetic.z(1), std::atan2(d.y(), d.x()), 1e-12);
  EXPECT_GT(synthetic.R.determinant(), 0.0);

  // A bearing from the anchor pose itself never triangulates; an anchor is dropped after
  // max_window propagations.
  opt.max_window = 3;
  DelayedInitializer short_window(opt);
  short_window.reset();
  EXPECT_FALSE(short_window.offer(bearing(1, 0.5, sb), &synthetic));
  EXPECT_FALSE(short_window.offer(bearing(1, 0.9, sb), &synthetic));
  EXPECT_EQ(short_window.pending(), 1);
  for (int k = 0; k < 4; ++k) short_window.propagate(motion, o, Q, 1.0);
  EXPECT_EQ(short_window.pending(), 0);
}

// ---- every estimator on the Table II scenario ---------------------------------------------

sim::CircleScenario shortTable2(int loops) {
  sim::CircleScenario sc = sim::table2Scenario();
  sc.loops = loops;
  return sc;
}

TEST(Table2Scenario, IsTheTableOneCircleWithABearingSensor) {
  const sim::CircleScenario t1, t2 = sim::table2Scenario();
  EXPECT_NEAR(sim::trajectoryCircle(t2).radius, t2.v / t2.w, 0.01);
  EXPECT_NEAR(t2.v / t2.w, t1.v / t1.w, 1e-12);
  EXPECT_EQ(t2.v, 0.5);
  EXPECT_EQ(t2.wheel_noise_fraction, 0.01);
  EXPECT_NEAR(t2.bearing_noise, 2.0 * core::kPi / 180.0, 1e-15);
  EXPECT_EQ(sim::poseCount(t2), 1258u);
  const core::Recording rec = sim::simulate(shortTable2(1), 4);
  EXPECT_EQ(rec.measurement->name(), "bearing-only");
  int measurements = 0;
  for (const core::Step& s : rec.steps)
    for (const core::Observation& o : s.observations) {
      ASSERT_EQ(o.z.size(), 1);
      ASSERT_NEAR(o.R(0, 0), t2.bearing_noise * t2.bearing_noise, 1e-18);
      ++measurements;
    }
  EXPECT_GT(measurements, 0);
  // The map of Table I, drawn with the same numbers around this trajectory's circle (whose
  // centre is 0.125 m further along x): the same offsets from the path and polar angles.
  const core::Recording rec1 = sim::simulate(t1, 4);
  const sim::Circle c1 = sim::trajectoryCircle(t1), c2 = sim::trajectoryCircle(t2);
  ASSERT_EQ(rec1.truth_landmarks.size(), rec.truth_landmarks.size());
  for (const auto& [id, p1] : rec1.truth_landmarks) {
    const Eigen::Vector2d d1 = p1 - c1.centre, d2 = rec.truth_landmarks.at(id) - c2.centre;
    EXPECT_NEAR(d2.norm() - c2.radius, d1.norm() - c1.radius, 1e-3) << id;
    EXPECT_NEAR(core::wrapAngle(std::atan2(d2.y(), d2.x()) - std::atan2(d1.y(), d1.x())), 0.0,
                1e-12)
        << id;
  }
}

// ---- the table2-low-noise variant (docs/simulation.md) -------------------------------------

/// Sample mean and standard deviation.
std::pair<double, double> meanAndSigma(const std::vector<double>& x) {
  double mean = 0.0, var = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  for (double v : x) var += (v - mean) * (v - mean);
  return {mean, std::sqrt(var / static_cast<double>(x.size() - 1))};
}

TEST(Table2LowNoise, SimulatesTable2WithTheTurnRateNoiseOnePercentOfW) {
  const sim::CircleScenario t2 = sim::table2Scenario(), low = sim::table2LowNoiseScenario();
  EXPECT_EQ(t2.turn_rate_noise_fraction, 0.0);  // the paper's: the wheels' noise
  EXPECT_EQ(low.turn_rate_noise_fraction, 0.01);
  const double sv = low.wheel_noise_fraction * low.v / std::sqrt(2.0);  // the wheels' v noise
  const double sw = 0.01 * low.w;                                       // 5e-4 rad/s
  const double sw_wheels = std::sqrt(2.0) * low.wheel_noise_fraction * low.v / low.wheel_base;
  ASSERT_GT(sw_wheels, 20 * sw);  // the variant is a real change (0.0141 rad/s)

  const app::Scenario scenario = app::makeScenario("table2-low-noise", -1, 1);
  const core::Recording rec = scenario.simulate(9), plain = sim::simulate(t2, 9);
  ASSERT_EQ(rec.steps.size(), sim::poseCount(low));
  ASSERT_EQ(plain.steps.size(), rec.steps.size());
  std::vector<double> v_err, w_err;
  for (std::size_t k = 0; k < rec.steps.size(); ++k) {
    const core::Step& step = rec.steps[k];
    ASSERT_NEAR(std::sqrt(step.Q(0, 0)), sv, 1e-15) << k;  // what the filters are told
    ASSERT_NEAR(std::sqrt(step.Q(1, 1)), sw, 1e-15) << k;
    ASSERT_EQ(step.Q(0, 1), 0.0);
    v_err.push_back(step.control(0) - low.v);
    w_err.push_back(step.control(1) - low.w);
    // The same draws as plain Table II: the same v and bearings for a seed, only w differs.
    ASSERT_EQ(step.control(0), plain.steps[k].control(0)) << k;
    ASSERT_EQ(step.observations.size(), plain.steps[k].observations.size()) << k;
    for (std::size_t i = 0; i < step.observations.size(); ++i)
      ASSERT_EQ(step.observations[i].z, plain.steps[k].observations[i].z) << k;
  }
  // Sample statistics of the simulated odometry against the configured sigmas: n = 1258, so
  // the sample sigma is within 5 of its standard errors (sigma / sqrt(2 n), 2 %) of the truth,
  // the mean within 5 sigma / sqrt(n).
  const double n = static_cast<double>(w_err.size());
  const auto [w_mean, w_sigma] = meanAndSigma(w_err);
  EXPECT_NEAR(w_sigma, sw, 5 * sw / std::sqrt(2 * n)) << "turn-rate noise";
  EXPECT_LT(std::abs(w_mean), 5 * sw / std::sqrt(n));
  const auto [v_mean, v_sigma] = meanAndSigma(v_err);
  EXPECT_NEAR(v_sigma, sv, 5 * sv / std::sqrt(2 * n)) << "speed noise";
  EXPECT_LT(std::abs(v_mean), 5 * sv / std::sqrt(n));
  double cross = 0.0;  // independent of v's noise
  for (std::size_t k = 0; k < w_err.size(); ++k) cross += v_err[k] * w_err[k] / (sv * sw);
  EXPECT_LT(std::abs(cross / n), 5 / std::sqrt(n));
  EXPECT_NE(rec.source.find("turn_rate_noise_fraction=0.01"), std::string::npos) << rec.source;

  sim::CircleScenario bad = low;
  bad.turn_rate_noise_fraction = -0.01;
  EXPECT_THROW(sim::simulate(bad, 1), std::invalid_argument);
}

// The filters' Q is the simulator's: with the measurements removed, every filter's heading
// variance grows by exactly dt^2 sw^2 per step (phi' = phi + w dt is linear, so the EKFs' (40)
// and the UKFs' unscented propagation agree), through the path a Monte-Carlo study takes.
TEST(Table2LowNoise, EveryFilterPropagatesWithTheSimulatorsTurnRateNoise) {
  sim::CircleScenario sc = sim::table2LowNoiseScenario();
  sc.loops = 1;
  core::Recording rec = sim::simulate(sc, 5);
  for (core::Step& s : rec.steps) s.observations.clear();
  const double sw = 0.01 * sc.w, p0 = sc.start_sigma_phi * sc.start_sigma_phi;
  for (const std::string& name : bearingOnlyEstimators()) {
    const replay::EstimatorRun run = replay::runAndScore(rec, name, {});
    ASSERT_EQ(run.failure_step, -1) << name;
    const std::vector<double>& hv = run.errors.heading_var;
    ASSERT_EQ(hv.size(), rec.steps.size()) << name;
    for (std::size_t k = 0; k < hv.size(); ++k) {
      const double expected = p0 + static_cast<double>(k) * sc.dt * sc.dt * sw * sw;
      ASSERT_NEAR(hv[k], expected, 1e-9 * expected) << name << " step " << k;
    }
  }
}

class EveryEstimatorBearingOnly : public ::testing::TestWithParam<std::string> {};

INSTANTIATE_TEST_SUITE_P(BearingOnly, EveryEstimatorBearingOnly,
                         ::testing::ValuesIn(bearingOnlyEstimators()), [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (c == '-' || c == '.') c = '_';
                           return n;
                         });

TEST_P(EveryEstimatorBearingOnly, CovarianceStaysFinitePositiveSemidefinite) {
  const core::Recording rec = sim::simulate(shortTable2(2), 11);
  auto est = registry::makeEstimator(GetParam(), {});
  int bad_steps = 0;
  replay::replay(rec, *est, [&](int k, const estimators::SlamState& s) {
    const Eigen::MatrixXd P = s.cov();
    const bool finite = s.mean().allFinite() && P.allFinite();
    const double scale = P.diagonal().cwiseAbs().maxCoeff();
    const double asym = (P - P.transpose()).cwiseAbs().maxCoeff();
    const double min_eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(P).eigenvalues()(0);
    if (!finite || asym > 1e-12 * scale || min_eig < -1e-9 * scale) {
      if (bad_steps++ < 3)
        ADD_FAILURE() << GetParam() << " step " << k << ": finite " << finite << ", asymmetry "
                      << asym << ", smallest eigenvalue " << min_eig;
    }
  });
  EXPECT_EQ(bad_steps, 0);
  EXPECT_EQ(est->state().landmarkCount(), static_cast<int>(rec.landmarkCount()));
  EXPECT_GT(est->counters().deferred, 0);
  EXPECT_EQ(est->counters().initializations, est->state().landmarkCount());
}

TEST_P(EveryEstimatorBearingOnly, ZeroNoiseRecordingReproducesTheTruth) {
  sim::CircleScenario sc = shortTable2(1);
  sc.noise = false;
  sc.wheel_noise_fraction = 1e-5;
  sc.bearing_noise = 1e-5;
  sc.start_sigma_xy = 1e-6;
  sc.start_sigma_phi = 1e-7;
  const core::Recording rec = sim::simulate(sc, 5);
  const replay::EstimatorRun run = replay::runAndScore(rec, GetParam(), {});
  const bool ekf = GetParam().find("ekf") != std::string::npos;
  const double tol = ekf ? 1e-9 : 1e-5;
  double worst = 0;
  for (std::size_t k = 0; k < rec.steps.size(); ++k)
    worst = std::max(worst, std::sqrt(run.errors.position_sq[k] + run.errors.heading_sq[k]));
  EXPECT_LT(worst, tol) << GetParam();
  EXPECT_EQ(run.result.final_map.size(), rec.landmarkCount());
  for (const auto& [id, m] : run.result.final_map)
    EXPECT_LT((m.p - rec.truth_landmarks.at(id)).norm(), tol) << GetParam() << " landmark " << id;
}

/// The estimator `name` on `rec` with its Jacobians logged, stepped here so that the analytic
/// nullspace N = [I2, J p_R; 0 0 1; I2, J p_L1; ...] of the paper's system can be built at the
/// points the estimator's rules name: for the Ideal-EKF the true robot pose at the first
/// logged measurement and the true landmarks; for the FEJ-/OC-EKF the robot's and landmarks'
/// nullspace entries that tests/linearization_points.h derives from the estimates alone; for
/// the Std-EKF (which has no such point) the same FEJ entries.
struct ObservabilityRun {
  Eigen::MatrixXd M;  ///< the observability matrix (54) of the logged Jacobians
  Eigen::MatrixXd N;  ///< the analytic nullspace, slots in the estimator's order
};

ObservabilityRun observabilityRun(const core::Recording& rec, const std::string& name) {
  estimators::EstimatorOptions opt;
  opt.log_jacobians = true;
  auto est = registry::makeEstimator(name, opt);
  testing::LinearizationPoints points(name == "std-ekf" ? "fej-ekf" : name, rec);
  est->reset(rec);
  int first_step = -1;
  Eigen::Vector2d robot_entry = Eigen::Vector2d::Zero();
  std::map<int, Eigen::Vector2d> landmark_entry;
  for (std::size_t k = 0; k < rec.steps.size(); ++k) {
    const core::Step& step = rec.steps[k];
    if (k > 0) {
      std::vector<int> ids;
      for (const auto& o : step.observations) ids.push_back(o.landmark_id);
      const core::Step& prev = rec.steps[k - 1];
      const estimators::SlamState posterior = est->state();
      est->setUpcomingLandmarkIds(ids);
      est->propagate(prev.control, prev.Q, step.t - prev.t);
      points.propagation(static_cast<int>(k) - 1, posterior, est->state().robot(), ids);
    }
    for (const auto& obs : step.observations) {
      const bool mapped = est->state().slotOf(obs.landmark_id) >= 0;
      const core::Pose2 x_R = est->state().robot();
      est->observe(obs);
      const int slot = est->state().slotOf(obs.landmark_id);
      if (!mapped && slot >= 0)
        points.initialization(static_cast<int>(k), x_R, obs.landmark_id,
                              est->state().landmark(slot));
      if (first_step < 0 && !est->jacobianLog().empty() && !est->jacobianLog().back().propagation) {
        first_step = static_cast<int>(k);
        robot_entry =
            name == "ideal-ekf" ? Eigen::Vector2d(rec.truth.at(k).head<2>()) : points.robotEntry();
      }
    }
  }
  ObservabilityRun r;
  const int landmarks = est->state().landmarkCount();
  r.M = eval::observabilityMatrix(est->jacobianLog(), landmarks);
  r.N = Eigen::MatrixXd::Zero(3 + 2 * landmarks, 3);
  auto block = [&](int row, const Eigen::Vector2d& p) {
    r.N.block<2, 2>(row, 0).setIdentity();
    r.N(row, 2) = -p.y();
    r.N(row + 1, 2) = p.x();
  };
  block(0, robot_entry);
  r.N(2, 2) = 1.0;
  for (int slot = 0; slot < landmarks; ++slot) {
    const int id = est->state().ids()[slot];
    block(3 + 2 * slot,
          name == "ideal-ekf" ? rec.truth_landmarks.at(id) : points.landmarkEntry(id));
  }
  return r;
}

double maxAbsOf(const Eigen::MatrixXd& A) { return A.size() ? A.cwiseAbs().maxCoeff() : 0.0; }

// Section V-B for bearing-only SLAM: the observability matrix (54) of each estimator's own
// Jacobians (the synthetic range-bearing initialisations included) against the analytic
// unobservable directions: two global translations and one rotation.
TEST(BearingOnlyObservability, OcVariantsKeepTheThreeDimensionalNullspace) {
  const core::Recording rec = sim::simulate(shortTable2(2), 3);
  const std::map<std::string, int> expected = {
      {"ideal-ekf", 3}, {"fej-ekf", 3}, {"oc-ekf", 3}, {"oc-ukf", 3}, {"std-ekf", 2}};
  for (const auto& [name, dim] : expected) {
    estimators::EstimatorOptions opt;
    opt.log_jacobians = true;
    auto est = registry::makeEstimator(name, opt);
    replay::replay(rec, *est);
    const Eigen::MatrixXd M =
        eval::observabilityMatrix(est->jacobianLog(), est->state().landmarkCount());
    const eval::NullspaceAnalysis a = eval::analyzeNullspace(M);
    const auto& s = a.singular_values;
    EXPECT_EQ(a.dimension, dim) << name << ": smallest singular values (relative) "
                                << (s.tail(4) / s(0)).transpose();
  }
  // The OC-UKF's three directions are the span of its own inferred entries [Pi; N_Lj] (65),
  // which need not have the analytic form (M does not annihilate the pure translation
  // [I2; 0 0; I2; ...] here), so it is checked by the
  // dimension above and by OcUkfNullspaceEntriesHaveFullRank below.
  // The EKFs against the analytic N at the points their rules name (observabilityRun): the
  // Ideal-, FEJ- and OC-EKF annihilate all three columns and their numerical nullspace is the
  // span of N; the Std-EKF annihilates the translations only.
  for (const std::string name : {"ideal-ekf", "fej-ekf", "oc-ekf", "std-ekf"}) {
    const ObservabilityRun r = observabilityRun(rec, name);
    const eval::NullspaceAnalysis a = eval::analyzeNullspace(r.M);
    const double scale = a.singular_values(0) * (1.0 + maxAbsOf(r.N));
    // The global translation needs no linearisation point: H = A [-I2, -J dp, I2] (40)
    // annihilates N's first two columns by its form.
    EXPECT_LT(maxAbsOf(r.M * r.N.leftCols(2)), 1e-9 * scale) << name;
    const double rotation = maxAbsOf(r.M * r.N.col(2));
    if (name == "std-ekf") {
      EXPECT_GT(rotation, 1e-3 * scale) << name;
      EXPECT_EQ(a.dimension, 2) << name;
    } else {
      EXPECT_LT(rotation, 1e-9 * scale) << name;
      ASSERT_EQ(a.dimension, 3) << name;
      EXPECT_LT(eval::subspaceAngle(a.nullspace, r.N), 1e-6) << name;
    }
  }
  // The Std-UKF's inferred Jacobians keep fewer than the three unobservable directions.
  estimators::EstimatorOptions opt;
  opt.log_jacobians = true;
  auto std_ukf = registry::makeEstimator("std-ukf", opt);
  replay::replay(rec, *std_ukf);
  const eval::NullspaceAnalysis a = eval::analyzeNullspace(
      eval::observabilityMatrix(std_ukf->jacobianLog(), std_ukf->state().landmarkCount()));
  EXPECT_LT(a.dimension, 3);
}

// OC-UKF: the nullspace entries (57)/(60) of landmarks initialised by the delayed initialiser
// keep U = [Pi; N_Lj] (65) of rank 3 for every landmark.
TEST(BearingOnlyObservability, OcUkfNullspaceEntriesHaveFullRank) {
  const core::Recording rec = sim::simulate(shortTable2(1), 8);
  estimators::EstimatorOptions opt;
  // The OC-UKF's N_Lj entries (60) make U = [Pi; N_Lj] rank 3 for every landmark.
  estimators::ConstantSizeUkf ocu(estimators::RegressionPolicy::kObservabilityConstrained, opt);
  replay::replay(rec, ocu);
  ASSERT_TRUE(ocu.nullspaceInitialized());
  for (int slot = 0; slot < ocu.state().landmarkCount(); ++slot) {
    Eigen::Matrix<double, 5, 3> U;
    U << ocu.propagatedRobotNullspace(), ocu.landmarkNullspace(slot);
    const Eigen::FullPivLU<Eigen::Matrix<double, 5, 3>> lu(U);
    EXPECT_EQ(lu.rank(), 3) << slot;
  }
}

// Table II's headline: the OC-UKF is more consistent than the standard EKF and UKF.
TEST(BearingOnlyMonteCarlo, ShortStudyRanksOcUkfAboveTheStandardFilters) {
  const sim::CircleScenario sc = shortTable2(3);
  auto simulate_run = [sc](std::uint64_t s) { return sim::simulate(sc, s); };
  replay::MonteCarloOptions o;
  o.runs = 6;
  o.seed = 1;
  o.threads = 2;
  const std::vector<std::string> names = {"oc-ukf", "std-ukf", "std-ekf"};
  const auto mc = replay::runMonteCarlo(simulate_run, names, o);
  std::map<std::string, eval::ErrorSummary> s;
  for (const auto& e : mc.estimators) {
    EXPECT_EQ(e.failed_runs, 0) << e.name;
    s[e.name] = e.accumulator.summary();
  }
  for (const char* bad : {"std-ukf", "std-ekf"})
    EXPECT_LT(s["oc-ukf"].robot_pose_nees, s[bad].robot_pose_nees) << bad;
  EXPECT_LT(s["oc-ukf"].landmark_position_nees, s["std-ekf"].landmark_position_nees);
}
}  // namespace

}  // namespace ocslam
