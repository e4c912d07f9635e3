#pragma once
// The g2o text format for planar landmark SLAM (docs/formats.md, "g2o"), read and written:
//
//   VERTEX_SE2   id x y theta                          a robot pose (map frame)
//   VERTEX_XY    id x y                                a landmark position (map frame)
//   EDGE_SE2     i j dx dy dtheta  I11 I12 I13 I22 I23 I33
//                                  pose j in the frame of pose i, and the upper triangle (row by
//                                  row) of the INFORMATION of g2o's error, which lives in the
//                                  frame of the measured pose j
//   EDGE_SE2_XY  i l x y  I11 I12 I22
//                                  landmark l in the frame of pose i, and its information
//   FIX          id                optional; only the first pose of the odometry chain
//
// Loading maps the graph onto a Recording exactly as the Victoria Park graph loader does:
// RelativePoseModel odometry (the EDGE_SE2 records must form one chain through every pose) and
// CartesianModel measurements, one step per pose in chain order, Step::t = the step index.
//
// Writing turns any recording with known correspondences into that graph. Relative-pose
// odometry and Cartesian measurements map one to one; other models are linearised at the
// measured control and the measured (range, bearing), which loses information
// (docs/formats.md says what).

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ocslam/core/measurement_model.h"
#include "ocslam/core/motion_model.h"
#include "ocslam/core/recording.h"

namespace ocslam::io {

struct G2oOptions {
  /// Standard deviation of the start prior per axis (m, m, rad). start is the VERTEX_SE2 value
  /// of the chain's first pose; start_cov = start_sigma^2 I fixes the gauge there.
  double start_sigma = 1e-5;
};

/// Loads a g2o file. Throws core::InputError "file:line: ..." on an unknown record, a wrong field
/// count, a number that is not finite or outside the io value ranges, an id outside [0, 2^31-1],
/// a vertex declared twice, an edge whose vertices are not declared before it with the right
/// type, odometry that does not continue the chain, a pose the chain never reaches, a FIX of
/// another pose than the first, or an information matrix that is not positive definite or whose
/// inverse has a variance that is not a normal double.
core::Recording loadG2o(const std::string& path, const G2oOptions& options = {});

/// Where the writer puts the vertices.
enum class G2oVertices {
  kDeadReckoning,  ///< the controls integrated from start; landmarks at their first sighting
  kTruth,          ///< the recording's TRUTH poses and TRUTH_CORNER landmarks
  kEstimates,      ///< G2oWriteOptions::poses and ::landmarks (a MAP reference)
};

struct G2oWriteOptions {
  G2oVertices vertices = G2oVertices::kDeadReckoning;
  std::vector<core::Pose2> poses;            ///< kEstimates: one per step
  std::map<int, Eigen::Vector2d> landmarks;  ///< kEstimates: every observed landmark id
  /// A direction of the odometry increment that no control noise reaches (the unicycle's and
  /// the car's sideways motion) gets this standard deviation (m), as in ocslam-map's last stage
  /// (batch::MapOptions::lateral_sigma).
  double lateral_sigma = 1e-6;
  std::string comment;  ///< '#' lines after the header comment (may be empty or several lines)
};

/// One EDGE_SE2 in g2o's convention.
struct G2oPoseEdge {
  Eigen::Vector3d measurement = Eigen::Vector3d::Zero();  ///< dx, dy, dtheta
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();
};

/// One EDGE_SE2_XY in g2o's convention.
struct G2oPointEdge {
  Eigen::Vector2d measurement = Eigen::Vector2d::Zero();  ///< x, y in the pose's frame
  Eigen::Matrix2d information = Eigen::Matrix2d::Identity();
};

/// The edge from a step with control o and noise Q held for dt: the measurement is the motion
/// model's increment at o; the increment's covariance D Q D^T (D its Jacobian at o), with
/// directions below lateral_sigma^2 raised to it, is inverted and rotated into the frame of the
/// measured pose. Throws std::invalid_argument if it is not finite.
G2oPoseEdge g2oPoseEdge(const core::MotionModel& motion, const ControlVec& o, const ControlCov& Q,
                        double dt, double lateral_sigma);
/// The edge of a measurement z with noise R: r(z), with information A^T R^-1 A, A = dh/dr at
/// r(z). Throws std::invalid_argument for a model that is not invertible or not 2-D.
G2oPointEdge g2oPointEdge(const core::MeasurementModel& measurement, const MeasVec& z,
                          const MeasCov& R);

/// The file's text. Pose ids are 0..N-1 in step order, landmark ids N, N+1, ... by increasing
/// landmark id. Throws std::invalid_argument for what the format cannot hold: an observation
/// without a correspondence (id -1), a measurement model that is not invertible, kTruth
/// without truth, kEstimates of the wrong size, a number that is not finite or is subnormal.
std::string g2oText(const core::Recording& recording, const G2oWriteOptions& options = {});

/// Writes g2oText through io::AtomicFile.
void writeG2o(const core::Recording& recording, const std::string& path,
              const G2oWriteOptions& options = {});

}  // namespace ocslam::io
