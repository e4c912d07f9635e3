// The optimised paths (one-pass symmetric covariance downdate, in-place cross-covariance
// propagation and augmentation, hand-written 2 x 2 Kalman gain, fixed-size sigma-point
// transforms, GEMM moments of the full-state UKF) give the estimates of straightforward
// textbook implementations written here with dense matrices (full n x n Phi, full m x n H), to
// 1e-9 relative to the scale of the compared quantity, on fixed recordings.
// This file holds the unit-tier cases (tests/README.md); the topic's other tiers are in
// optimized_paths_dataset_test.cpp.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <functional>
#include <map>
#include <optional>
#include <random>

#include "linearization_points.h"
#include "ocslam/estimators/constant_size_ukf.h"
#include "ocslam/estimators/full_state_ukf.h"
#include "ocslam/estimators/slam_state.h"
#include "ocslam/io/victoria_park_isam.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/sim/simulator.h"
#include "optimized_paths_fixtures.h"
#include "test_support.h"
namespace ocslam {
namespace {

// ------------------------------------------------------------------------------------------
// The covariance kernels.

TEST(OptimizedPaths, SymmetricDowndateMatchesDenseAndStaysExactlySymmetric) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g;
  for (int n : {1, 2, 3, 5, 8, 17, 33, 64, 101, 257}) {
    for (int m : {1, 2}) {
      const int ld = n + 7;  // a leading dimension larger than n, as in a reserved SlamState
      MatrixXd B(n, n);
      for (int i = 0; i < B.size(); ++i) B(i) = g(rng);
      MatrixXd store = MatrixXd::Constant(ld, n, 42.0);
      store.topRows(n) = B * B.transpose() + MatrixXd::Identity(n, n);
      MatrixXd W(n, m);
      for (int i = 0; i < W.size(); ++i) W(i) = 0.3 * g(rng);
      const MatrixXd expected = store.topRows(n) - W * W.transpose();
      estimators::symmetricDowndate(store.data(), ld, n, W.data(), W.outerStride(), m);
      const MatrixXd got = store.topRows(n);
      EXPECT_TRUE(near(got, expected)) << "n " << n << " m " << m;
      EXPECT_EQ(maxAbs(got - got.transpose()), 0.0) << "n " << n << " m " << m;
      EXPECT_EQ(store.bottomRows(ld - n).cwiseAbs().minCoeff(), 42.0) << "wrote past n";
      EXPECT_EQ(store.bottomRows(ld - n).cwiseAbs().maxCoeff(), 42.0) << "wrote past n";
    }
  }
}

/// A SlamState with `landmarks` landmarks and a random symmetric covariance.
estimators::SlamState randomState(int landmarks, std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  estimators::SlamState s(core::Pose2(0.1, 0.2, 0.3), Eigen::Matrix3d::Identity(), 2);
  for (int l = 0; l < landmarks; ++l)
    s.addLandmark(100 + l, Eigen::Vector2d(g(rng), g(rng)), MatrixXd::Zero(2, s.dim()),
                  Eigen::Matrix2d::Identity());
  const int n = s.dim();
  MatrixXd B(n, n);
  for (int i = 0; i < B.size(); ++i) B(i) = g(rng);
  s.cov() = B * B.transpose();
  s.symmetrize();
  return s;
}

TEST(OptimizedPaths, TiledMirrorAndSymmetrizeMatchTheElementwiseDefinitions) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g;
  for (int landmarks : {0, 1, 15, 16, 40}) {
    estimators::SlamState s = randomState(landmarks, rng);
    const int n = s.dim();
    MatrixXd P(n, n);
    for (int i = 0; i < P.size(); ++i) P(i) = g(rng);
    s.cov() = P;
    s.mirrorLowerToUpper();
    MatrixXd expected = P;
    for (int j = 0; j < n; ++j)
      for (int i = j + 1; i < n; ++i) expected(j, i) = P(i, j);
    EXPECT_EQ(maxAbs(MatrixXd(s.cov()) - expected), 0.0) << landmarks;
    s.cov() = P;
    s.symmetrize();
    EXPECT_EQ(maxAbs(MatrixXd(s.cov()) - 0.5 * (P + P.transpose())), 0.0) << landmarks;
  }
}

TEST(OptimizedPaths, InPlaceAugmentationMatchesTheDenseCrossBlock) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> g;
  for (int landmarks : {0, 3, 20}) {
    estimators::SlamState a = randomState(landmarks, rng);
    estimators::SlamState b = a;
    Eigen::Matrix<double, 2, 3> A_x;
    for (int i = 0; i < 6; ++i) A_x(i) = g(rng);
    Eigen::Matrix2d P_LL;
    P_LL << 2.0, 0.3, 0.4, 1.0;  // not symmetric: both paths symmetrise it
    const MatrixXd P_Lx = A_x * MatrixXd(a.cov().topRows(3));
    a.addLandmark(7, Eigen::Vector2d(1, 2), P_Lx, P_LL);
    b.addLandmarkFromRobot(7, Eigen::Vector2d(1, 2), A_x, P_LL);
    EXPECT_TRUE(near(b.mean(), a.mean()));
    EXPECT_TRUE(near(b.cov(), a.cov()));
    EXPECT_EQ(maxAbs(MatrixXd(b.cov()) - MatrixXd(b.cov()).transpose()), 0.0);
    EXPECT_EQ(b.slotOf(7), a.slotOf(7));
  }
}

core::Recording circleRecording() {
  sim::CircleScenario sc;
  sc.loops = 1;
  sc.landmarks = 12;
  return sim::simulate(sc, 21);
}

INSTANTIATE_TEST_SUITE_P(OptimizedPaths, EveryConstantSizeEstimator,
                         ::testing::ValuesIn(constantSizeEstimators()), [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

TEST_P(EveryConstantSizeEstimator, EveryStepMatchesTheDenseTextbookStepOnACircle) {
  const core::Recording rec = circleRecording();
  estimators::EstimatorOptions opt;
  opt.log_jacobians = true;
  auto est = registry::makeEstimator(GetParam(), opt);
  Oracle(rec, *est).run();
}

/// Full-state UKF: sigma points over the whole state (with the control or the measurement
/// appended), sums over the points one by one, a dense update with P_xz.
class TextbookFullUkf {
 public:
  explicit TextbookFullUkf(const core::Recording& rec) : rec_(rec) {
    x_ = rec.start;
    x_(2) = wrapped(x_(2));
    P_ = rec.start_cov;
  }
  void propagate(const ControlVec& o, const ControlCov& Q, double dt) {
    const int n = static_cast<int>(x_.size()), no = static_cast<int>(o.size());
    VectorXd mean(n + no);
    mean << x_, o;
    MatrixXd Pxx = MatrixXd::Zero(n + no, n + no);
    Pxx.topLeftCorner(n, n) = P_;
    Pxx.bottomRightCorner(no, no) = Q;
    const Ut ut = textbookUt(mean, Pxx,
                             [&](const VectorXd& v) -> VectorXd {
                               VectorXd y = v.head(n);
                               y.head<3>() =
                                   rec_.motion->propagate(v.head<3>(), ControlVec(v.tail(no)), dt);
                               return y;
                             },
                             {2});
    x_ = ut.y_bar;
    x_(2) = wrapped(x_(2));
    P_ = 0.5 * (ut.Pyy + ut.Pyy.transpose());
  }
  void observe(const core::Observation& obs) {
    const core::MeasurementModel& h = *rec_.measurement;
    const int n = static_cast<int>(x_.size()), m = h.dim();
    const auto it = slot_.find(obs.landmark_id);
    if (it == slot_.end()) {
      VectorXd mean(n + m);
      mean << x_, obs.z;
      MatrixXd Pxx = MatrixXd::Zero(n + m, n + m);
      Pxx.topLeftCorner(n, n) = P_;
      Pxx.bottomRightCorner(m, m) = obs.R;
      const Ut ut = textbookUt(mean, Pxx,
                               [&](const VectorXd& v) -> VectorXd {
                                 VectorXd y(n + 2);
                                 y << v.head(n), h.inverse(v.head<3>(), MeasVec(v.tail(m)));
                                 return y;
                               },
                               {2});
      x_ = ut.y_bar;
      x_(2) = wrapped(x_(2));
      P_ = 0.5 * (ut.Pyy + ut.Pyy.transpose());
      slot_[obs.landmark_id] = n;
      return;
    }
    const int li = it->second;
    const Ut ut = textbookUt(
        x_, P_,
        [&](const VectorXd& v) -> VectorXd {
          return h.predict(v.head<3>(), Eigen::Vector2d(v.segment<2>(li)));
        },
        angleRows(h));
    MeasVec z_hat = ut.y_bar;
    for (int r : angleRows(h)) z_hat(r) = wrapped(z_hat(r));
    const MatrixXd S = ut.Pyy + MatrixXd(obs.R);
    const MatrixXd K = ut.Pyx.transpose() * S.inverse();
    x_ += K * VectorXd(h.difference(obs.z, z_hat));
    x_(2) = wrapped(x_(2));
    P_ = P_ - K * S * K.transpose();
    P_ = 0.5 * (P_ + P_.transpose());
  }
  const VectorXd& x() const { return x_; }
  const MatrixXd& P() const { return P_; }

 private:
  const core::Recording& rec_;
  VectorXd x_;
  MatrixXd P_;
  std::map<int, int> slot_;
};

TEST(OptimizedPaths, StdEkfMatchesADenseTextbookEkfOverAWholeRecording) {
  compareWholeRun<TextbookEkf>(circleRecording(), "std-ekf");
}

TEST(OptimizedPaths, FullStateUkfMatchesATextbookFullStateUkfOverAWholeRecording) {
  sim::CircleScenario sc;
  sc.loops = 1;
  sc.landmarks = 6;
  compareWholeRun<TextbookFullUkf>(sim::simulate(sc, 8), "full-ukf");
}
}  // namespace

}  // namespace ocslam
