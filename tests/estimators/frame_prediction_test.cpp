// The estimator's answer to the association's question (estimators::Estimator::predictNextFrame,
// estimators/frame_prediction.h): its state at the next pose, predicted before propagating, on
// a unicycle step small enough to propagate by hand.

#include "ocslam/estimators/frame_prediction.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "ocslam/core/recording.h"
#include "ocslam/models/range_bearing_model.h"
#include "ocslam/models/unicycle_model.h"
#include "ocslam/registry/estimator_registry.h"

namespace ocslam {
namespace {

// The hand-computed figures below are sums of a few products of short decimals: exact up to
// the rounding of those decimals in binary.
constexpr double kDecimalRounding = 1e-15;

/// A recording that starts at (1, 2, 0) with a correlated position-heading prior and one
/// unicycle step; the landmark 4 at (4, 6) is seen from the start (range 5, bearing atan2(4, 3)).
core::Recording oneStep() {
  core::Recording rec;
  rec.source = "one unicycle step";
  rec.motion = std::make_shared<models::UnicycleModel>();
  rec.measurement = std::make_shared<models::RangeBearingModel>();
  rec.start = core::Pose2(1.0, 2.0, 0.0);
  rec.start_cov << 0.01, 0.0, 0.0,  //
      0.0, 0.02, 0.005,             //
      0.0, 0.005, 0.03;
  core::Step s;
  s.t = 0.0;
  s.control = ControlVec(2);
  s.control << 2.0, 0.5;  // v = 2 m/s, w = 0.5 rad/s
  s.Q = Eigen::Vector2d(0.04, 0.01).asDiagonal();
  core::Observation o;
  o.landmark_id = 4;
  o.z = Eigen::Vector2d(5.0, std::atan2(4.0, 3.0));
  o.R = Eigen::Vector2d(0.01, 1e-4).asDiagonal();
  s.observations = {o};
  rec.steps.push_back(s);
  core::Step next = s;
  next.t = 0.5;
  next.observations.clear();
  rec.steps.push_back(next);
  return rec;
}

TEST(FramePrediction, IsOneEkfPropagationOfTheRobotBlockWithTheLandmarksAsTheyAre) {
  // By hand, for dt = 0.5: the increment d = (v dt, 0) = (1, 0), dphi = w dt = 0.25, so at
  // heading 0 the pose goes to (2, 2, 0.25). Phi_R = [[I, J (p' - p)], [0, 1]] with
  // J (1, 0) = (0, 1); G_R = [[C(0) dd/do], [ddphi/do]] = [[0.5, 0], [0, 0], [0, 0.5]].
  //   Phi P Phi^T = [[0.01, 0, 0], [0, 0.02 + 2 * 0.005 + 0.03, 0.005 + 0.03], [0, 0.035, 0.03]]
  //   G Q G^T     = diag(0.25 * 0.04, 0, 0.25 * 0.01)
  Eigen::Matrix3d Phi;
  Phi << 1, 0, 0, 0, 1, 1, 0, 0, 1;
  Eigen::Matrix3d P_RR;
  P_RR << 0.02, 0.0, 0.0, 0.0, 0.06, 0.035, 0.0, 0.035, 0.0325;
  const core::Recording rec = oneStep();
  const core::Step& step = rec.steps[0];
  for (const std::string name : {"std-ekf", "oc-ekf", "oc-ukf", "isam-like"}) {
    SCOPED_TRACE(name);
    auto est = registry::makeEstimator(name, {});
    est->reset(rec);
    est->observe(step.observations[0]);
    ASSERT_EQ(est->state().landmarkCount(), 1);
    const estimators::SlamState before = est->state();
    const estimators::FramePrediction next =
        est->predictNextFrame(step.control, step.Q, rec.steps[1].t - step.t);
    // The robot as an EKF propagation predicts it (from the robot block after the update).
    const Eigen::Matrix3d P0 = before.robotCov();
    const core::Pose2 x0 = before.robot();
    const double c = std::cos(x0(2)), s = std::sin(x0(2));
    EXPECT_NEAR(next.robot.x(0), x0(0) + c * 1.0, kDecimalRounding);
    EXPECT_NEAR(next.robot.x(1), x0(1) + s * 1.0, kDecimalRounding);
    EXPECT_NEAR(next.robot.x(2), x0(2) + 0.25, kDecimalRounding);
    Eigen::Matrix3d Phi_at = Eigen::Matrix3d::Identity();
    Phi_at(0, 2) = -s * 1.0;
    Phi_at(1, 2) = c * 1.0;
    EXPECT_LT((next.robot.Phi - Phi_at).cwiseAbs().maxCoeff(), kDecimalRounding);
    Eigen::Matrix<double, 3, 2> G;
    G << 0.5 * c, 0.0, 0.5 * s, 0.0, 0.0, 0.5;
    const Eigen::Matrix3d expected = Phi_at * P0 * Phi_at.transpose() + G * step.Q * G.transpose();
    EXPECT_LT((next.robot.P_RR - expected).cwiseAbs().maxCoeff(), kDecimalRounding);
    // The landmarks are the estimator's own, and predicting changed nothing.
    EXPECT_EQ(next.landmarks, &est->state());
    EXPECT_EQ(est->state().robot(), before.robot());
    EXPECT_EQ(est->state().cov(), before.cov());
  }
  // Before any update the robot block is the prior, and the figures are those by hand above.
  auto est = registry::makeEstimator("oc-ekf", {});
  est->reset(rec);
  const estimators::FramePrediction next = est->predictNextFrame(step.control, step.Q, 0.5);
  EXPECT_LT((next.robot.x - core::Pose2(2.0, 2.0, 0.25)).cwiseAbs().maxCoeff(), kDecimalRounding);
  EXPECT_LT((next.robot.Phi - Phi).cwiseAbs().maxCoeff(), kDecimalRounding);
  EXPECT_LT((next.robot.P_RR - P_RR).cwiseAbs().maxCoeff(), kDecimalRounding);
  EXPECT_EQ(next.landmarks->landmarkCount(), 0);
}

}  // namespace
}  // namespace ocslam
