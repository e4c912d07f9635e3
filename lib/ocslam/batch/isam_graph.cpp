#include "ocslam/batch/isam_graph.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ocslam/batch/factors.h"
#include "ocslam/core/angles.h"

namespace ocslam::batch {

IsamGraph::IsamGraph() = default;
IsamGraph::~IsamGraph() = default;

void IsamGraph::reset(const core::Recording& recording, double lateral_sigma,
                      double tiny_start_sigma, const std::map<int, core::KnownLandmark>* known) {
  cartesian = measurementKind(recording) == MeasurementKind::kCartesian;  // throws if neither
  stiff_sigma = lateral_sigma;
  known_landmarks = known;
  manifold = std::make_unique<PlanarPoseManifold>();
  ceres::Problem::Options po;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem = std::make_unique<ceres::Problem>(po);

  // A landmark is only ever created by an observation: their count bounds the landmarks.
  max_poses = static_cast<int>(std::max<std::size_t>(recording.steps.size(), 1));
  max_landmarks = static_cast<int>(recording.measurementCount());
  storage.assign(3 * static_cast<std::size_t>(max_poses) + 2 * max_landmarks, 0.0);
  lin = storage;
  R.clear();
  delta.resize(0);
  // Gauge as the batch MAP's Gauge::kAuto: START's prior, or pose 0 held at START.
  first_fixed = startIsTiny(recording, tiny_start_sigma);
}

int IsamGraph::addVariable(const double* x, int dim, bool constant) {
  Var var;
  var.dim = dim;
  var.offset = dim == 3 ? 3 * static_cast<int>(pose_var.size())
                        : 3 * max_poses + 2 * static_cast<int>(landmark_var.size());
  if (dim == 3 && static_cast<int>(pose_var.size()) >= max_poses)
    throw std::logic_error("isam-like: more propagations than the recording has steps");
  if (dim == 2 && static_cast<int>(landmark_var.size()) >= max_landmarks)
    throw std::logic_error("isam-like: more landmarks than the recording has observations");
  const int v = static_cast<int>(vars.size());
  std::copy(x, x + dim, storage.data() + var.offset);
  std::copy(x, x + dim, lin.data() + var.offset);
  if (!constant) {
    // A pose enters as a new chain group (after the last pose, before the landmarks), a
    // landmark at the end of the block (batch/sparse_sqrt_information.h).
    var.col =
        R.addColumns(dim, dim == 3 ? SqrtInformation::Part::kChain : SqrtInformation::Part::kBlock);
    if (delta.size() < R.size()) {  // geometric growth, as R's own d
      Eigen::VectorXd grown =
          Eigen::VectorXd::Zero(std::max<Eigen::Index>(R.size(), 2 * delta.size()));
      grown.head(var.col) = delta.head(var.col);
      delta.swap(grown);
    }
    delta.segment(var.col, dim).setZero();
    tail_vars.push_back(v);
  }
  vars.push_back(var);
  (dim == 3 ? pose_var : landmark_var).push_back(v);
  if (dim == 3)
    problem->AddParameterBlock(value(v), 3, manifold.get());
  else
    problem->AddParameterBlock(value(v), 2);
  if (constant) problem->SetParameterBlockConstant(value(v));
  return v;
}

std::unique_ptr<ceres::CostFunction> IsamGraph::startPrior(const core::Recording& recording) const {
  return std::make_unique<ceres::AutoDiffCostFunction<StartPrior, 3, 3>>(new StartPrior(
      recording.start, sqrtInformation<3>(Eigen::Matrix3d(recording.start_cov), "START")));
}

std::unique_ptr<ceres::CostFunction> IsamGraph::startPrior(const core::Pose2& x0,
                                                           const Eigen::Matrix3d& W) const {
  return std::make_unique<ceres::AutoDiffCostFunction<StartPrior, 3, 3>>(new StartPrior(x0, W));
}

std::unique_ptr<ceres::CostFunction> IsamGraph::odometry(const core::MotionModel& motion,
                                                         const ControlVec& o, const ControlCov& Q,
                                                         double dt, double lateral_sigma,
                                                         const std::string& what) {
  OdometryFactor* factor = makeOdometryFactor(motion, o, Q, dt, lateral_sigma, &stiff_sigma, what);
  any_degenerate = any_degenerate || factor->degenerate();
  return std::make_unique<ceres::AutoDiffCostFunction<OdometryFactor, 3, 3, 3>>(factor);
}

std::unique_ptr<ceres::CostFunction> IsamGraph::measurement(const Eigen::Vector2d& z,
                                                            const Eigen::Matrix2d& R) const {
  const Eigen::Matrix2d W = sqrtInformation<2>(R, "measurement");
  if (cartesian)
    return std::make_unique<ceres::AutoDiffCostFunction<CartesianFactor, 2, 3, 2>>(
        new CartesianFactor(z, W));
  return std::make_unique<ceres::AutoDiffCostFunction<RangeBearingFactor, 2, 3, 2>>(
      new RangeBearingFactor(z, W));
}

std::unique_ptr<ceres::CostFunction> IsamGraph::knownPrior(const core::KnownLandmark& known) const {
  return std::make_unique<ceres::AutoDiffCostFunction<KnownLandmarkPrior, 2, 2>>(
      new KnownLandmarkPrior(known.p, known.sigma));
}

int IsamGraph::addFactor(std::unique_ptr<ceres::CostFunction> cost, int a, int b) {
  Factor f;
  f.cost = cost.get();
  f.vars = {{a, b}};
  f.nvars = b < 0 ? 1 : 2;
  f.rows = cost->num_residuals();
  // The problem takes ownership here.
  if (b < 0)
    problem->AddResidualBlock(cost.release(), nullptr, value(a));
  else
    problem->AddResidualBlock(cost.release(), nullptr, value(a), value(b));
  factors.push_back(f);
  return static_cast<int>(factors.size()) - 1;
}

bool IsamGraph::linearize(const ceres::CostFunction* cost, int a, int b, Linearization* out) {
  return evaluate(cost, a, b, storage, out);
}

bool IsamGraph::linearizeAtLinearizationPoint(const ceres::CostFunction* cost, int a, int b,
                                              Linearization* out) {
  return evaluate(cost, a, b, lin, out);
}

bool IsamGraph::evaluate(const ceres::CostFunction* cost, int a, int b,
                         const std::vector<double>& at, Linearization* out) const {
  const double* params[2] = {at.data() + vars[a].offset,
                             b < 0 ? nullptr : at.data() + vars[b].offset};
  double* jac[2] = {out->J[0].data(), out->J[1].data()};
  if (!cost->Evaluate(params, out->r.data(), jac)) return false;
  const int rows = cost->num_residuals();
  bool finite = true;
  for (int i = 0; i < rows; ++i) finite = finite && std::isfinite(out->r[i]);
  for (int k = 0; k < (b < 0 ? 1 : 2); ++k)
    for (int i = 0; i < rows * vars[k == 0 ? a : b].dim; ++i)
      finite = finite && std::isfinite(out->J[k][i]);
  return finite;
}

bool IsamGraph::linearize(const Factor& f, Linearization* out) {
  return linearize(f.cost, f.vars[0], f.nvars > 1 ? f.vars[1] : -1, out);
}

void IsamGraph::eliminate(const Factor& f, const Linearization& l) { eliminateRows(f, l, true); }

void IsamGraph::eliminateAtLinearizationPoint(const Factor& f, const Linearization& l) {
  eliminateRows(f, l, false);
}

void IsamGraph::eliminateRows(const Factor& f, const Linearization& l, bool at_estimate) {
  int cols[6];
  double vals[6];
  for (int i = 0; i < f.rows; ++i) {
    int count = 0;
    double rhs = -l.r[i];
    for (int k = 0; k < f.nvars; ++k) {
      const Var& var = vars[f.vars[k]];
      if (var.col < 0) continue;
      for (int c = 0; c < var.dim; ++c) {
        const double Jv = l.J[k][i * var.dim + c];
        cols[count] = var.col + c;
        vals[count++] = Jv;
        if (at_estimate) rhs += Jv * delta(var.col + c);
      }
    }
    R.addRow(cols, vals, count, rhs);
  }
}

void IsamGraph::setEstimate(int v, const double* x) {
  const Var& var = vars[v];
  double* value = storage.data() + var.offset;
  std::copy(x, x + var.dim, value);
  if (var.col < 0) return;
  const double* l = lin.data() + var.offset;
  for (int c = 0; c < var.dim; ++c) delta(var.col + c) = x[c] - l[c];
  if (var.dim == 3) delta(var.col + 2) = core::wrapAngle(delta(var.col + 2));
}

void IsamGraph::applyDelta(int v) {
  const Var& var = vars[v];
  if (var.col < 0) return;
  const double* l = lin.data() + var.offset;
  double* x = storage.data() + var.offset;
  for (int c = 0; c < var.dim; ++c) x[c] = l[c] + delta(var.col + c);
  if (var.dim == 3) x[2] = core::wrapAngle(x[2]);
}

void IsamGraph::applyDeltaAll() {
  for (std::size_t v = 0; v < vars.size(); ++v) applyDelta(static_cast<int>(v));
}

void IsamGraph::interpolate(const std::vector<double>& from, const std::vector<double>& to,
                            double alpha) {
  for (std::size_t i = 0; i < storage.size(); ++i) storage[i] = from[i] + alpha * (to[i] - from[i]);
  for (int v : pose_var) {
    double* x = value(v);
    const double* p0 = from.data() + vars[v].offset;
    const double* p1 = to.data() + vars[v].offset;
    x[2] = core::wrapAngle(p0[2] + alpha * core::wrapAngle(p1[2] - p0[2]));
  }
}

double IsamGraph::cost() {
  double total = 0.0;
  Linearization l;
  for (const Factor& f : factors) {
    const double* params[2] = {value(f.vars[0]), f.nvars > 1 ? value(f.vars[1]) : nullptr};
    f.cost->Evaluate(params, l.r.data(), nullptr);
    for (int i = 0; i < f.rows; ++i) total += 0.5 * l.r[i] * l.r[i];
  }
  return total;
}

}  // namespace ocslam::batch
