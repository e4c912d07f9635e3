// Rigid motions of the plane (core/se2.h): T_A_B maps frame-B coordinates into frame A,
// checked against hand-computed values, against each other (composition, inverse,
// associativity), through Ceres jets against the analytic Jacobian, and the Procrustes fit
// against known transforms and its own optimality.

#include "ocslam/core/se2.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "ocslam/core/angles.h"

namespace ocslam {
namespace {

using core::Se2d;
using Eigen::Vector2d;

// Hand values involve cos and sin of multiples of pi/2, exact to a few ulp of the operands.
constexpr double kHandTol = 1e-15;
// Chains of three random transforms with |t| < 10: a few ulp of their sizes.
constexpr double kChainTol = 1e-12;

constexpr double kHalfPi = core::kPi / 2;

TEST(Se2, NinetyDegreeTurnWithTranslationMapsPointsAndPoses) {
  const Se2d T_A_B(kHalfPi, Vector2d(1.0, 2.0));
  // R(90) (3, 4) = (-4, 3); plus t.
  const Vector2d p_A = T_A_B * Vector2d(3.0, 4.0);
  EXPECT_NEAR(p_A(0), -3.0, kHandTol);
  EXPECT_NEAR(p_A(1), 5.0, kHandTol);
  // A pose: its position so, its heading plus 90 degrees.
  const core::Pose2 x_A = T_A_B * core::Pose2(3.0, 4.0, 0.5);
  EXPECT_NEAR((x_A - core::Pose2(-3.0, 5.0, 0.5 + kHalfPi)).norm(), 0.0, kHandTol);
  // The heading is wrapped to (-pi, pi]: 3 + pi/2 - 2 pi.
  const core::Pose2 wrapped = T_A_B * core::Pose2(0.0, 0.0, 3.0);
  EXPECT_NEAR(wrapped(2), 3.0 + kHalfPi - 2 * core::kPi, kHandTol);
  // The inverse: -90 degrees and -R(-90) (1, 2) = -(2, -1).
  const Se2d T_B_A = T_A_B.inverse();
  EXPECT_DOUBLE_EQ(T_B_A.theta(), -kHalfPi);
  EXPECT_NEAR((T_B_A.translation() - Vector2d(-2.0, 1.0)).norm(), 0.0, kHandTol);
  const Vector2d p_B = T_B_A * p_A;
  EXPECT_NEAR((p_B - Vector2d(3.0, 4.0)).norm(), 0.0, 4 * kHandTol);
  // inverseTimes is T_B_A * p_A without forming T_B_A.
  EXPECT_NEAR((T_A_B.inverseTimes(p_A) - Vector2d(3.0, 4.0)).norm(), 0.0, 4 * kHandTol);
}

TEST(Se2, CompositionChainsTheFramesAsComputedByHand) {
  const Se2d T_A_B(kHalfPi, Vector2d(1.0, 2.0));
  const Se2d T_B_C(core::kPi, Vector2d(1.0, 0.0));
  // theta = 3 pi / 2, wrapped to -pi / 2; t = R(90) (1, 0) + (1, 2) = (1, 3).
  const Se2d T_A_C = T_A_B * T_B_C;
  EXPECT_NEAR(T_A_C.theta(), -kHalfPi, kHandTol);
  EXPECT_NEAR((T_A_C.translation() - Vector2d(1.0, 3.0)).norm(), 0.0, kHandTol);
  // (2, 5) in C: R(180) (2, 5) + (1, 0) = (-1, -5) in B; R(90) (-1, -5) + (1, 2) = (6, 1) in A.
  const Vector2d p_C(2.0, 5.0);
  EXPECT_NEAR((T_A_C * p_C - Vector2d(6.0, 1.0)).norm(), 0.0, 4 * kHandTol);
  EXPECT_NEAR((T_A_B * (T_B_C * p_C) - Vector2d(6.0, 1.0)).norm(), 0.0, 4 * kHandTol);
  // A pose is T_G_R: composing with it is transforming the pose, bit for bit.
  const core::Pose2 x_B(0.7, -1.2, 2.9);
  const core::Pose2 composed = (T_A_B * Se2d::fromPose(x_B)).toPose();
  const core::Pose2 transformed = T_A_B * x_B;
  for (int i = 0; i < 3; ++i) EXPECT_EQ(composed(i), transformed(i)) << i;
  EXPECT_EQ(Se2d::fromPose(x_B).toPose(), x_B);
  // The identity.
  EXPECT_EQ(Se2d().theta(), 0.0);
  EXPECT_EQ(Se2d() * p_C, p_C);
}

TEST(Se2, ComposedWithItsInverseIsTheIdentityAndCompositionIsAssociative) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-core::kPi, core::kPi), unit(-1.0, 1.0),
      coordinate(-10.0, 10.0);
  for (int trial = 0; trial < 100; ++trial) {
    SCOPED_TRACE(trial);
    const Se2d T(angle(rng), Vector2d(unit(rng), unit(rng)));
    for (const Se2d& I : {T * T.inverse(), T.inverse() * T}) {
      EXPECT_NEAR(I.theta(), 0.0, kHandTol);
      EXPECT_NEAR(I.translation().norm(), 0.0, kHandTol);
    }
    const Se2d A(angle(rng), Vector2d(coordinate(rng), coordinate(rng)));
    const Se2d B(angle(rng), Vector2d(coordinate(rng), coordinate(rng)));
    const Se2d C(angle(rng), Vector2d(coordinate(rng), coordinate(rng)));
    const Se2d left = (A * B) * C, right = A * (B * C);
    EXPECT_NEAR(core::wrapAngle(left.theta() - right.theta()), 0.0, kChainTol);
    EXPECT_NEAR((left.translation() - right.translation()).norm(), 0.0, kChainTol);
    // (A B)^-1 = B^-1 A^-1.
    const Se2d inv = (A * B).inverse(), inv_product = B.inverse() * A.inverse();
    EXPECT_NEAR(core::wrapAngle(inv.theta() - inv_product.theta()), 0.0, kChainTol);
    EXPECT_NEAR((inv.translation() - inv_product.translation()).norm(), 0.0, kChainTol);
  }
}

// The composition through jets of the six parameters (theta_a, t_a, theta_b, t_b) gives the
// analytic Jacobian of theta_c = theta_a + theta_b, t_c = R(theta_a) t_b + t_a:
// d t_c / d theta_a = J R(theta_a) t_b, d t_c / d t_a = I, d t_c / d t_b = R(theta_a).
TEST(Se2, JetsThroughTheCompositionGiveItsAnalyticJacobian) {
  using Jet = ceres::Jet<double, 6>;
  const double theta_a = 0.4, theta_b = -1.1;
  const Vector2d t_a(1.5, -0.5), t_b(-2.0, 3.0);
  const core::Se2<Jet> a(Jet(theta_a, 0), Eigen::Matrix<Jet, 2, 1>(Jet(t_a(0), 1), Jet(t_a(1), 2)));
  const core::Se2<Jet> b(Jet(theta_b, 3), Eigen::Matrix<Jet, 2, 1>(Jet(t_b(0), 4), Jet(t_b(1), 5)));
  const core::Se2<Jet> c = a * b;
  const double ca = std::cos(theta_a), sa = std::sin(theta_a);
  Eigen::Matrix<double, 3, 6> expected;
  // Columns: theta_a, t_a (x, y), theta_b, t_b (x, y).
  expected << 1, 0, 0, 1, 0, 0,                      // theta_c
      -sa * t_b(0) - ca * t_b(1), 1, 0, 0, ca, -sa,  // t_c x
      ca * t_b(0) - sa * t_b(1), 0, 1, 0, sa, ca;    // t_c y
  Eigen::Matrix<double, 3, 6> jacobian;
  jacobian.row(0) = c.theta().v.transpose();
  jacobian.row(1) = c.translation()(0).v.transpose();
  jacobian.row(2) = c.translation()(1).v.transpose();
  EXPECT_NEAR((jacobian - expected).norm(), 0.0, kHandTol * 10);
  // The values are the double composition's.
  const Se2d c_double = Se2d(theta_a, t_a) * Se2d(theta_b, t_b);
  EXPECT_NEAR(c.theta().a, c_double.theta(), kHandTol);  // jets wrap by atan2(sin, cos)
  EXPECT_EQ(c.translation()(0).a, c_double.translation()(0));
  // inverseTimes: d (R(theta)^T (p - t)) / d p = R(theta)^T.
  using Jet2 = ceres::Jet<double, 2>;
  const core::Se2<Jet2> T(Jet2(theta_a), Eigen::Matrix<Jet2, 2, 1>(Jet2(t_a(0)), Jet2(t_a(1))));
  const Eigen::Matrix<Jet2, 2, 1> r =
      T.inverseTimes(Eigen::Matrix<Jet2, 2, 1>(Jet2(t_b(0), 0), Jet2(t_b(1), 1)));
  EXPECT_NEAR(r(0).v(0), ca, kHandTol);
  EXPECT_NEAR(r(0).v(1), sa, kHandTol);
  EXPECT_NEAR(r(1).v(0), -sa, kHandTol);
  EXPECT_NEAR(r(1).v(1), ca, kHandTol);
}

TEST(Se2, ProcrustesFitRecoversAKnownTransformFromNoiselessPoints) {
  // Three points by hand: B (0, 0), (2, 0), (0, 2) turned by 90 degrees and moved by (1, 1).
  // Centred, H00 + H11 = 12/9 - 12/9 = 0 and H01 - H10 = 24/9 + 24/9: theta = atan2(+, 0).
  const std::vector<Vector2d> in_b = {{0.0, 0.0}, {2.0, 0.0}, {0.0, 2.0}};
  const std::vector<Vector2d> in_a = {{1.0, 1.0}, {1.0, 3.0}, {-1.0, 1.0}};
  const Se2d hand = core::fitSe2(in_b, in_a);
  EXPECT_NEAR(hand.theta(), kHalfPi, kHandTol);
  EXPECT_NEAR((hand.translation() - Vector2d(1.0, 1.0)).norm(), 0.0, 4 * kHandTol);

  const Se2d T_A_B(0.7, Vector2d(3.0, -2.0));
  std::vector<Vector2d> b, a;
  for (int i = 0; i < 20; ++i) {
    b.emplace_back(std::cos(0.3 * i) * i, std::sin(0.5 * i));
    a.push_back(T_A_B * b.back());
  }
  const Se2d fit = core::fitSe2(b, a);
  EXPECT_NEAR(fit.theta(), 0.7, kChainTol);
  EXPECT_NEAR((fit.translation() - T_A_B.translation()).norm(), 0.0, kChainTol);
}

// With noise the fit is the least-squares minimum: the cost rises along every parameter.
TEST(Se2, ProcrustesFitIsTheLeastSquaresMinimumOfNoisyPoints) {
  std::mt19937 rng(9);
  std::normal_distribution<double> noise(0.0, 0.3);
  const Se2d T_A_B(-2.5, Vector2d(-1.0, 4.0));
  std::vector<Vector2d> b, a;
  for (int i = 0; i < 30; ++i) {
    b.emplace_back(0.5 * i, std::cos(0.2 * i) * 3.0);
    a.push_back(T_A_B * b.back() + Vector2d(noise(rng), noise(rng)));
  }
  const auto cost = [&](const Se2d& T) {
    double sum = 0.0;
    for (std::size_t i = 0; i < b.size(); ++i) sum += (T * b[i] - a[i]).squaredNorm();
    return sum;
  };
  const Se2d fit = core::fitSe2(b, a);
  const double best = cost(fit);
  constexpr double kStep = 1e-4;  // small against the fit, large against rounding of the cost
  for (int k = 0; k < 3; ++k) {
    for (double sign : {-1.0, 1.0}) {
      Eigen::Vector3d x = fit.toPose();
      x(k) += sign * kStep;
      EXPECT_GT(cost(Se2d::fromPose(x)), best) << k << " " << sign;
    }
  }
}

TEST(Se2, ProcrustesFitOfFewerThanTwoDistinctPointsIsTheIdentity) {
  const auto isIdentity = [](const Se2d& T) {
    return T.theta() == 0.0 && T.translation() == Vector2d::Zero();
  };
  EXPECT_TRUE(isIdentity(core::fitSe2({}, {})));
  EXPECT_TRUE(isIdentity(core::fitSe2({{1.0, 2.0}}, {{5.0, -3.0}})));
  // Two points that coincide in B: H = 0.
  EXPECT_TRUE(isIdentity(core::fitSe2({{1.0, 2.0}, {1.0, 2.0}}, {{5.0, -3.0}, {6.0, -3.0}})));
  // Only the first min(sizes) pairs count: one pair here.
  EXPECT_TRUE(isIdentity(core::fitSe2({{1.0, 2.0}, {3.0, 0.0}}, {{5.0, -3.0}})));
}

}  // namespace
}  // namespace ocslam
