// Jacobians of the motion models (unicycle, relative pose, Ackermann) and the measurement models
// against central numerical differentiation, the Ackermann car against its world-frame equations,
// and the inverse measurement models against the forward ones.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <tuple>

#include "ocslam/core/angles.h"
#include "ocslam/models/ackermann_model.h"
#include "ocslam/models/range_bearing_model.h"
#include "ocslam/models/relative_pose_model.h"
#include "ocslam/models/unicycle_model.h"

namespace ocslam {
namespace {

using core::Pose2;

constexpr double kStep = 1e-6;

template <class F>
Eigen::MatrixXd numericJacobian(F f, const Eigen::VectorXd& x) {
  const Eigen::VectorXd y0 = f(x);
  Eigen::MatrixXd J(y0.size(), x.size());
  for (int i = 0; i < x.size(); ++i) {
    Eigen::VectorXd xp = x, xm = x;
    xp(i) += kStep;
    xm(i) -= kStep;
    Eigen::VectorXd d = f(xp) - f(xm);
    J.col(i) = d / (2 * kStep);
  }
  return J;
}

TEST(UnicycleModel, PropagationJacobiansMatchNumericalDifferentiation) {
  models::UnicycleModel model;
  const double dt = 0.7;
  ControlVec o(2);
  o << 0.4, -0.3;
  const Pose2 x(1.2, -0.5, 2.9);
  const Pose2 x1 = model.propagate(x, o, dt);
  // Phi_R evaluated at (p_k, p_k+1) must equal df/dx_R at the same point.
  const Eigen::Matrix3d Phi = core::MotionModel::robotJacobian(x.head<2>(), x1.head<2>());
  auto fx = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
    Pose2 y = model.propagate(v, o, dt);
    y(2) = core::unwrapNear(y(2), x1(2));
    return y;
  };
  EXPECT_LT((Phi - numericJacobian(fx, x)).norm(), 1e-8);
  auto fo = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
    Pose2 y = model.propagate(x, v, dt);
    y(2) = core::unwrapNear(y(2), x1(2));
    return y;
  };
  const ControlJac G = model.noiseJacobian(x(2), o, dt);
  EXPECT_LT((Eigen::MatrixXd(G) - numericJacobian(fo, Eigen::VectorXd(o))).norm(), 1e-8);
}

TEST(UnicycleModel, HeadingIsWrapped) {
  models::UnicycleModel model;
  ControlVec o(2);
  o << 0.0, 1.0;
  const Pose2 y = model.propagate(Pose2(0, 0, 3.0), o, 1.0);
  EXPECT_NEAR(y(2), 4.0 - 2 * core::kPi, 1e-12);
}

template <class Model>
void checkMeasurementJacobians(const Model& model) {
  const Pose2 x(0.3, -1.1, -2.7);
  const Eigen::Vector2d pL(2.5, 0.9);
  MeasJacRobot H_R;
  MeasJacLandmark H_L;
  model.jacobians(x(2), pL - x.head<2>(), &H_R, &H_L);
  const MeasVec z0 = model.predict(x, pL);
  auto f = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
    MeasVec z = model.predict(v.head<3>(), v.tail<2>());
    for (int i = 0; i < z.size(); ++i)
      if (model.isAngle(i)) z(i) = core::unwrapNear(z(i), z0(i));
    return z;
  };
  Eigen::VectorXd v(5);
  v << x, pL;
  const Eigen::MatrixXd J = numericJacobian(f, v);
  EXPECT_LT((Eigen::MatrixXd(H_R) - J.leftCols(3)).norm(), 1e-7) << model.name();
  EXPECT_LT((Eigen::MatrixXd(H_L) - J.rightCols(2)).norm(), 1e-7) << model.name();
}

TEST(MeasurementModels, JacobiansMatchNumericalDifferentiation) {
  checkMeasurementJacobians(models::RangeBearingModel());
  checkMeasurementJacobians(models::CartesianModel());
  checkMeasurementJacobians(models::BearingOnlyModel());
}

TEST(MeasurementModels, InverseRecoversTheLandmark) {
  const Pose2 x(-3.0, 2.0, 1.9);
  const Eigen::Vector2d pL(-1.0, 5.5);
  for (const core::MeasurementModel* m : std::initializer_list<const core::MeasurementModel*>{
           new models::RangeBearingModel(), new models::CartesianModel()}) {
    EXPECT_LT((m->inverse(x, m->predict(x, pL)) - pL).norm(), 1e-12) << m->name();
    delete m;
  }
}

TEST(MeasurementModels, BearingIsWrappedAndDifferencesWrap) {
  models::RangeBearingModel rb;
  const MeasVec z = rb.predict(Pose2(0, 0, 3.0), Eigen::Vector2d(-1.0, -0.2));
  EXPECT_GT(z(1), -core::kPi);
  EXPECT_LE(z(1), core::kPi);
  MeasVec a(2), b(2);
  a << 1.0, 3.1;
  b << 1.0, -3.1;
  EXPECT_NEAR(rb.difference(a, b)(1), 6.2 - 2 * core::kPi, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// The motion models of the datasets: RelativePoseModel (Victoria Park graph) and AckermannModel
// (Victoria Park raw)

/// Central differences of f at x, step scaled to |x_i|.
Eigen::MatrixXd scaledNumericJacobian(
    const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& x) {
  const Eigen::VectorXd y0 = f(x);
  Eigen::MatrixXd J(y0.size(), x.size());
  for (int i = 0; i < x.size(); ++i) {
    const double h = 1e-6 * std::max(1.0, std::abs(x(i)));
    Eigen::VectorXd xp = x, xm = x;
    xp(i) += h;
    xm(i) -= h;
    J.col(i) = (f(xp) - f(xm)) / (2 * h);
  }
  return J;
}

Eigen::VectorXd incrementVector(const core::MotionModel& m, const ControlVec& o, double dt) {
  const core::BodyIncrement inc = m.increment(o, dt);
  return Eigen::Vector3d(inc.d.x(), inc.d.y(), inc.dphi);
}

/// Relative agreement of the analytic increment Jacobian with central differences (1e-6).
void expectIncrementJacobian(const core::MotionModel& model, const ControlVec& o, double dt) {
  const Eigen::MatrixXd analytic = model.incrementJacobian(o, dt);
  const Eigen::MatrixXd numeric = scaledNumericJacobian(
      [&](const Eigen::VectorXd& v) { return incrementVector(model, ControlVec(v), dt); },
      Eigen::VectorXd(o));
  ASSERT_EQ(analytic.rows(), 3);
  ASSERT_EQ(analytic.cols(), model.controlDim());
  EXPECT_LE((analytic - numeric).norm(), 1e-6 * std::max(1.0, numeric.norm()))
      << "analytic\n"
      << analytic << "\nnumeric\n"
      << numeric;

  // And the propagated pose's noise Jacobian G_R = d f / d o at a heading.
  const core::Pose2 x(3.0, -2.0, 2.5);
  const core::Pose2 x1 = model.propagate(x, o, dt);
  const Eigen::MatrixXd G = model.noiseJacobian(x(2), o, dt);
  const Eigen::MatrixXd G_num = scaledNumericJacobian(
      [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
        core::Pose2 y = model.propagate(x, ControlVec(v), dt);
        y(2) = core::unwrapNear(y(2), x1(2));
        return y;
      },
      Eigen::VectorXd(o));
  EXPECT_LE((G - G_num).norm(), 1e-6 * std::max(1.0, G_num.norm()));
}

TEST(RelativePoseModel, IncrementIsTheControlAndSe2Composition) {
  models::RelativePoseModel model;
  EXPECT_EQ(model.controlDim(), 3);
  EXPECT_EQ(model.name(), "relative-pose");
  ControlVec o(3);
  o << 0.3, -0.1, 0.05;
  const core::BodyIncrement a = model.increment(o, 0.1), b = model.increment(o, 7.0);
  EXPECT_EQ(a.d, Eigen::Vector2d(0.3, -0.1));
  EXPECT_EQ(a.dphi, 0.05);
  EXPECT_EQ(b.d, a.d);  // dt is ignored
  // x_j = x_i (+) o: rotate the translation by the heading of x_i.
  const core::Pose2 x(1.0, 2.0, core::kPi / 2);
  const core::Pose2 y = model.propagate(x, o, 0.0);
  EXPECT_NEAR(y(0), 1.0 + 0.1, 1e-12);
  EXPECT_NEAR(y(1), 2.0 + 0.3, 1e-12);
  EXPECT_NEAR(y(2), core::kPi / 2 + 0.05, 1e-12);
}

TEST(RelativePoseModel, JacobianMatchesNumericalDifferentiation) {
  models::RelativePoseModel model;
  ControlVec o(3);
  o << 0.25, 0.01, -0.02;
  expectIncrementJacobian(model, o, 0.2);
  EXPECT_TRUE(Eigen::Matrix3d(model.incrementJacobian(o, 0.2)).isIdentity());
}

TEST(AckermannModel, DefaultsAreTheVictoriaParkCar) {
  const models::AckermannModel::Parameters p;
  EXPECT_EQ(p.L, 2.83);
  EXPECT_EQ(p.H, 0.76);
  EXPECT_EQ(p.a, 3.78);  // L + 0.95: laser ahead of the rear axle
  EXPECT_EQ(p.b, 0.5);
  EXPECT_EQ(models::AckermannModel().controlDim(), 2);
}

TEST(AckermannModel, MatchesTheGuivantNebotWorldFrameEquations) {
  // SOURCE.md writes the model directly in the world frame; the body-increment form must agree.
  const models::AckermannModel::Parameters p{2.5, 0.7, 3.4, 0.45};
  const models::AckermannModel model(p);
  const double dt = 0.025, ve = 4.2, alpha = -0.31, phi = 0.8;
  ControlVec o(2);
  o << ve, alpha;
  const core::Pose2 x(-67.6, -41.7, phi);
  const core::Pose2 y = model.propagate(x, o, dt);
  const double vc = ve / (1 - std::tan(alpha) * p.H / p.L);
  const double w = vc / p.L * std::tan(alpha);
  EXPECT_NEAR(y(0),
              x(0) + dt * (vc * std::cos(phi) - w * (p.a * std::sin(phi) + p.b * std::cos(phi))),
              1e-12);
  EXPECT_NEAR(y(1),
              x(1) + dt * (vc * std::sin(phi) + w * (p.a * std::cos(phi) - p.b * std::sin(phi))),
              1e-12);
  EXPECT_NEAR(y(2), phi + dt * w, 1e-12);
  EXPECT_NEAR(model.centreSpeed(ve, alpha), vc, 1e-12);

  // Straight ahead: no turn, the laser moves with the encoder speed.
  o << 3.0, 0.0;
  const core::BodyIncrement straight = model.increment(o, 0.5);
  EXPECT_NEAR(straight.d.x(), 1.5, 1e-15);
  EXPECT_EQ(straight.d.y(), 0.0);
  EXPECT_EQ(straight.dphi, 0.0);
}

TEST(AckermannModel, JacobianMatchesNumericalDifferentiation) {
  const models::AckermannModel model;
  for (const auto& [ve, alpha, dt] :
       {std::tuple{4.5, 0.3, 0.025}, std::tuple{1.2, -0.55, 0.214}, std::tuple{0.0, 0.2, 0.1},
        std::tuple{6.6, 0.0, 1.0}, std::tuple{-0.05, -0.59, 0.025}}) {
    SCOPED_TRACE("ve=" + std::to_string(ve) + " alpha=" + std::to_string(alpha));
    ControlVec o(2);
    o << ve, alpha;
    expectIncrementJacobian(model, o, dt);
  }
}

}  // namespace
}  // namespace ocslam
