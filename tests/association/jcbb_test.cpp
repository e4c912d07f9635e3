// JCBB (association/jcbb.h) on a frame built by hand: three landmarks in a row and a robot whose
// along-track position is uncertain, so that every observation alone fits several landmarks and
// only the joint test, which sees that all innovations share the robot's error, finds the
// assignment the frame was made from.

#include "ocslam/association/jcbb.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "ocslam/association/frame_linearization.h"
#include "ocslam/estimators/slam_state.h"
#include "ocslam/models/range_bearing_model.h"

namespace ocslam {
namespace {

using association::FrameLinearization;
using association::Jcbb;
using association::LandmarkLinearization;
using association::Pairing;

constexpr double kSigmaAlong = 1.0;      // robot x, m
constexpr double kSigmaAcross = 0.01;    // robot y, m (heading known exactly)
constexpr double kSigmaLandmark = 0.01;  // per axis, m
constexpr double kSigmaMeasured = 0.01;  // per axis, m

struct Frame {
  estimators::SlamState state;
  FrameLinearization lin;
  std::vector<core::Observation> observations;
};

/// Landmarks at (5, 0), (6, 0), (7, 0); the robot at the origin with heading 0, its estimate
/// 0.6 m ahead of where it really is, so the landmarks are seen 0.6 m farther: (5.6, 0),
/// (6.6, 0), (7.6, 0); and a fourth detection at (6.1, 0) that is clutter. The measurement is
/// Cartesian in the robot frame: z = p_L - p_R, H_R = [-I, (y_L, -x_L)], H_L = I, no
/// robot-landmark or landmark-landmark correlation, so
///   S_j = H_R P_RR H_R^T + P_LL = diag(sa^2 + sl^2, sc^2 + sl^2)
/// and the innovations of any two pairings share Cov = diag(sa^2, sc^2), the robot's error.
Frame rowOfThree() {
  Frame f;
  Eigen::Matrix3d P_RR = Eigen::Matrix3d::Zero();
  P_RR(0, 0) = kSigmaAlong * kSigmaAlong;
  P_RR(1, 1) = kSigmaAcross * kSigmaAcross;
  f.state = estimators::SlamState(core::Pose2::Zero(), P_RR);
  const double var_l = kSigmaLandmark * kSigmaLandmark;
  f.lin.robot.P_RR = P_RR;
  f.lin.m = 2;
  for (int j = 0; j < 3; ++j) {
    const Eigen::Vector2d p(5.0 + j, 0.0);
    f.state.addLandmark(10 + j, p, Eigen::MatrixXd::Zero(2, f.state.dim()),
                        var_l * Eigen::Matrix2d::Identity());
    LandmarkLinearization L;
    L.z_hat = p;
    L.H_R = MeasJacRobot(2, 3);
    L.H_R << -1, 0, p.y(), 0, -1, -p.x();
    L.H_L = Eigen::Matrix2d::Identity();
    L.P_RL.setZero();
    L.S = Eigen::Vector2d(P_RR(0, 0) + var_l, P_RR(1, 1) + var_l).asDiagonal();
    f.lin.slots.push_back(L);
  }
  for (double x : {5.6, 6.6, 7.6, 6.1}) {
    core::Observation o;
    o.z = Eigen::Vector2d(x, 0.0);
    o.R = kSigmaMeasured * kSigmaMeasured * Eigen::Matrix2d::Identity();
    f.observations.push_back(o);
  }
  // The individual distances (the along-track innovation only: the across one is 0), all
  // within chi2(2, 0.99) = 9.21, so every pair is individually compatible.
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) {
      const double nu = f.observations[i].z(0) - (5.0 + j);
      const double s = P_RR(0, 0) + var_l + kSigmaMeasured * kSigmaMeasured;
      f.lin.compatible.push_back({nu * nu / s, i, j});
    }
  std::sort(f.lin.compatible.begin(), f.lin.compatible.end());
  return f;
}

TEST(Jcbb, FindsTheAssignmentTheFrameWasMadeFromAndLeavesTheClutterOut) {
  const Frame f = rowOfThree();
  const models::CartesianModel model;
  Jcbb jcbb(0.99, 20, 100000);
  std::vector<int> pairing;
  ASSERT_TRUE(jcbb.pair(f.lin, f.state, model, f.observations, &pairing));
  // The three detections of the row with the three landmarks, in order: their innovations are
  // all +0.6 m, the robot's error, and jointly d2 = 3 * 0.6^2 / (3 + eps) (eps = 2e-4, the
  // independent variances over the shared one), well inside chi2(6, 0.99) = 16.8. Any other
  // hypothesis with three pairings has innovations that differ by at least 0.5 m, which the
  // 0.014 m independent noise cannot explain; the clutter at 6.1 m stays unpaired.
  EXPECT_EQ(pairing, (std::vector<int>{0, 1, 2, -1}));
  // Nearest neighbour, taking the pairs by increasing d2, would give the 6 m landmark to the
  // clutter (d2 0.01, the smallest) and the 7 m one to the 6.6 m detection (0.16), leaving the
  // 7.6 m detection unpaired.
  EXPECT_EQ(f.lin.compatible.front().obs, 3);
  EXPECT_EQ(f.lin.compatible.front().target, 1);
  EXPECT_GT(jcbb.nodes(), 3);
}

TEST(Jcbb, LeavesTheFrameToTheCallerBeyondItsLimits) {
  const Frame f = rowOfThree();
  const models::CartesianModel model;
  const std::vector<int> untouched = {7, 7, 7, 7};
  // Four observations have a compatible landmark: more than three is beyond the size limit.
  Jcbb small(0.99, 3, 100000);
  std::vector<int> pairing = untouched;
  EXPECT_FALSE(small.pair(f.lin, f.state, model, f.observations, &pairing));
  EXPECT_EQ(pairing, untouched);
  // One extension is not enough to finish the search.
  Jcbb poor(0.99, 20, 1);
  EXPECT_FALSE(poor.pair(f.lin, f.state, model, f.observations, &pairing));
  EXPECT_EQ(pairing, untouched);
  EXPECT_THROW(Jcbb(1.0, 20, 1), std::invalid_argument);
  EXPECT_THROW(Jcbb(0.99, 0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace ocslam
