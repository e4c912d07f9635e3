#pragma once
// Small fixed-capacity Eigen types used on the per-step path. "Dynamic with a maximum" sizes keep
// the storage on the stack (no heap allocation per step) while letting one code path serve
// 1-D (bearing-only), 2-D (range-bearing, Cartesian) measurements and 2-D/3-D controls.

#include <Eigen/Core>

namespace ocslam {

constexpr int kMaxControlDim = 3;                 // (v, w), (speed, steering) or (dx, dy, dphi)
constexpr int kMaxMeasurementDim = 2;             // range-bearing / Cartesian; bearing-only uses 1
constexpr int kMaxSigmaDim = 3 + kMaxControlDim;  // robot pose plus control, or pose + landmark

using ControlVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxControlDim, 1>;
using ControlCov =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxControlDim, kMaxControlDim>;
/// 3 x n_o: derivative of the pose increment [d; dphi] with respect to the control.
using ControlJac = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxControlDim>;

using MeasVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxMeasurementDim, 1>;
using MeasCov = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxMeasurementDim,
                              kMaxMeasurementDim>;
/// m x 2: gradient of h with respect to the robot-frame landmark position r.
using MeasJacRel = Eigen::Matrix<double, Eigen::Dynamic, 2, 0, kMaxMeasurementDim, 2>;
/// m x 3 and m x 2 blocks of a measurement Jacobian (robot pose, landmark position).
using MeasJacRobot = Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxMeasurementDim, 3>;
using MeasJacLandmark = Eigen::Matrix<double, Eigen::Dynamic, 2, 0, kMaxMeasurementDim, 2>;

using SigmaVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxSigmaDim, 1>;
using SigmaMat =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxSigmaDim, kMaxSigmaDim>;

}  // namespace ocslam
