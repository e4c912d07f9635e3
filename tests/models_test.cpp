// Jacobians of the unicycle and measurement models against central numerical differentiation,
// and the inverse models against the forward ones.

#include <gtest/gtest.h>

#include "ocslam/models/range_bearing_model.h"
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

}  // namespace
}  // namespace ocslam
