#pragma once
// IsamGraph: the incremental smoother's factor graph (docs/estimators.md, "Incremental smoothing
// (isam-like)"): its variables (every pose and landmark, in one buffer at stable addresses), its
// factors (batch/factors.h, the batch MAP problem's own, mirrored in a ceres::Problem for the
// fallback), their linearisation at the current estimate, and the square-root information
// factor R (batch/sparse_sqrt_information.h) that the linearised rows are eliminated into.
// Internal to batch/isam_like*.cpp and batch/isam16.cpp: Ceres is only forward-declared here.

#include <Eigen/Core>
#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ocslam/batch/normal_equations.h"
#include "ocslam/batch/sparse_sqrt_information.h"
#include "ocslam/core/motion_model.h"
#include "ocslam/core/recording.h"
#include "ocslam/core/types.h"

namespace ceres {
class CostFunction;
class Manifold;
class Problem;
}  // namespace ceres

namespace ocslam::batch {

struct IsamGraph {
  struct Var {
    int offset = 0;  ///< into storage and lin
    int dim = 0;     ///< 3 (pose) or 2 (landmark)
    int col = -1;    ///< first column of R; -1: held constant (pose 0 at START)
  };
  struct Factor {
    ceres::CostFunction* cost = nullptr;  ///< owned by the problem
    std::array<int, 2> vars{{-1, -1}};
    int nvars = 0;
    int rows = 0;
  };
  /// A factor's residual and whitened Jacobians (row-major rows x dim) at the current estimate.
  struct Linearization {
    std::array<double, 3> r{};
    std::array<std::array<double, 9>, 2> J{};
  };

  IsamGraph();
  ~IsamGraph();
  IsamGraph(const IsamGraph&) = delete;
  IsamGraph& operator=(const IsamGraph&) = delete;

  /// An empty graph for `recording` (its measurement kind, throwing for bearing-only and other
  /// models; room for every step's pose and every observation's landmark), with `known` the
  /// KNOWN priors' landmarks and `lateral_sigma` the odometry factors' stiff sigma; pose 0 is
  /// held at START when START's sigma is below `tiny_start_sigma` (batch MAP's Gauge::kAuto).
  void reset(const core::Recording& recording, double lateral_sigma, double tiny_start_sigma,
             const std::map<int, core::KnownLandmark>* known);

  double* value(int v) { return storage.data() + vars[v].offset; }
  double* newestPose() { return value(pose_var.back()); }
  bool isPose(int v) const { return vars[v].dim == 3; }

  /// A new variable at x (dim 3: pose, 2: landmark); unless `constant`, with columns in R.
  int addVariable(const double* x, int dim, bool constant);

  // The factors (batch/factors.h), made but not yet in the graph: linearise them, then addFactor.
  /// START's prior (batch MAP's Gauge::kAuto when START is not tiny).
  std::unique_ptr<ceres::CostFunction> startPrior(const core::Recording& recording) const;
  /// A prior on pose 0 at x0 with square-root information W (upper triangular, W^T W the
  /// information): iSAM 1.6's loader's, W = 100 I (batch/isam16.h).
  std::unique_ptr<ceres::CostFunction> startPrior(const core::Pose2& x0,
                                                  const Eigen::Matrix3d& W) const;
  /// The odometry factor of a propagation (throws with `what` if its covariance is not finite);
  /// notes in any_degenerate whether it has a stiff direction.
  std::unique_ptr<ceres::CostFunction> odometry(const core::MotionModel& motion,
                                                const ControlVec& o, const ControlCov& Q, double dt,
                                                double lateral_sigma, const std::string& what);
  /// The measurement factor of the recording's kind (range-bearing or Cartesian), z with
  /// covariance R (throws if R is not positive definite).
  std::unique_ptr<ceres::CostFunction> measurement(const Eigen::Vector2d& z,
                                                   const Eigen::Matrix2d& R) const;
  /// A KNOWN landmark's prior.
  std::unique_ptr<ceres::CostFunction> knownPrior(const core::KnownLandmark& known) const;

  /// Registers a factor on variables a (and b) with Ceres, which takes ownership, and in the
  /// factor list.
  int addFactor(std::unique_ptr<ceres::CostFunction> cost, int a, int b = -1);

  /// Residual and Jacobians of `cost` on (a, b) at the current estimate; false if not finite.
  bool linearize(const ceres::CostFunction* cost, int a, int b, Linearization* out);
  /// The same for factor f of the graph.
  bool linearize(const Factor& f, Linearization* out);
  /// Residual and Jacobians of `cost` on (a, b) at R's linearisation point `lin` (not the
  /// estimate): iSAM 1.6's rows between batch steps (batch/isam16.h). False if not finite.
  bool linearizeAtLinearizationPoint(const ceres::CostFunction* cost, int a, int b,
                                     Linearization* out);

  /// Eliminates factor f's rows, linearised by `l` at the current estimate, into R:
  /// J (delta - delta_hat) = -r, i.e. J delta = -r + J delta_hat (delta_hat: current solution).
  void eliminate(const Factor& f, const Linearization& l);
  /// Eliminates factor f's rows, linearised by `l` at the linearisation point `lin`
  /// (linearizeAtLinearizationPoint), into R: J delta = -r, whatever the current solution.
  void eliminateAtLinearizationPoint(const Factor& f, const Linearization& l);

  /// Variable v takes the estimate x (the state's, which the Kalman form of the same rows keeps
  /// equal to R's solution): storage = x, delta = x [-] lin, so that the next row is
  /// linearised at x and enters R relative to it.
  void setEstimate(int v, const double* x);
  /// estimate of variable v = lin [+] delta (the pose manifold's Plus, heading wrapped).
  void applyDelta(int v);
  /// applyDelta for every variable.
  void applyDeltaAll();
  /// storage = from + alpha (to - from), each heading along its wrapped difference.
  void interpolate(const std::vector<double>& from, const std::vector<double>& to, double alpha);
  /// 0.5 |r|^2 over every factor at the current estimate.
  double cost();
  /// linearize() at the values `at` (storage: the estimate; lin: R's linearisation point).
  bool evaluate(const ceres::CostFunction* cost, int a, int b, const std::vector<double>& at,
                Linearization* out) const;
  /// eliminate() (at_estimate: relative to the current solution delta) or
  /// eliminateAtLinearizationPoint() (J delta = -r).
  void eliminateRows(const Factor& f, const Linearization& l, bool at_estimate);

  // Declared before the problem: the problem refers to it and is destroyed first.
  std::unique_ptr<ceres::Manifold> manifold;
  std::unique_ptr<ceres::Problem> problem;  ///< the same factors, for the Ceres fallback
  // Every variable lives in one buffer allocated at reset (stable addresses for Ceres): poses
  // at 3 k, landmarks at landmark_base + 2 slot. `lin` holds the linearisation point of R.
  std::vector<double> storage, lin;
  int max_poses = 0, max_landmarks = 0;
  std::vector<Var> vars;
  std::vector<int> pose_var, landmark_var;  ///< var of pose k, of landmark slot s
  std::vector<Factor> factors;
  std::vector<int> tail_vars;  ///< variables whose columns are in R's tail
  SqrtInformation R;
  NormalEquations normal;  ///< the batch steps' J^T J and its Cholesky factor
  Eigen::VectorXd delta;   ///< per column of R: estimate = lin [+] delta
  bool first_fixed = false;
  bool cartesian = false;       ///< Cartesian measurements (else range-bearing)
  double stiff_sigma = 0.0;     ///< the odometry factors' stiff sigma (batch/factors.h), from reset
  bool any_degenerate = false;  ///< some odometry factor has a stiff (lateral) direction
  const std::map<int, core::KnownLandmark>* known_landmarks = nullptr;
};

}  // namespace ocslam::batch
