#pragma once
// The helpers shared by the tiers of isam16_*test.cpp (tests/README.md): a hand-built
// recording and the dense reference of iSAM 1.6's schedule, with its own linearisation code and
// Eigen's dense Cholesky, that the estimator (batch/isam16.h) is checked against step by step
// (docs/estimators.md, "iSAM 1.6 (isam-1.6)").

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ocslam/batch/isam16.h"
#include "ocslam/core/angles.h"
#include "ocslam/models/range_bearing_model.h"
#include "ocslam/models/relative_pose_model.h"
#include "ocslam/replay/replay_engine.h"

namespace ocslam {
namespace {

// Agreement with the dense reference: both solve the same linear systems, R by Givens rotations
// and one Cholesky per batch step against Eigen's dense Cholesky of the normal equations, so
// they differ by rounding (cond(H) eps |x|, about 1e-12 here).
constexpr double kAgreement = 1e-9;  // m, rad (estimates); relative to the largest variance

// ------------------------------------------------------------------------------------------
// A hand-built recording: relative-pose odometry with a full covariance around a loop of
// landmarks, range-bearing (or Cartesian) measurements, deterministic "noise" (sines, the same
// on every platform).

inline double pseudoNoise(int i) { return std::sin(1.7 * i + 0.3) + 0.5 * std::sin(5.3 * i + 1.1); }

inline core::Recording handBuiltRecording(int poses, bool cartesian) {
  core::Recording rec;
  rec.source = "hand-built loop";
  rec.motion = std::make_shared<models::RelativePoseModel>();
  if (cartesian)
    rec.measurement = std::make_shared<models::CartesianModel>();
  else
    rec.measurement = std::make_shared<models::RangeBearingModel>();
  rec.start = core::Pose2(0.5, -0.2, 0.1);
  rec.start_cov = 1e-6 * Eigen::Matrix3d::Identity();
  const std::vector<Eigen::Vector2d> landmarks = {{3, -1}, {6, 1},  {7, 5},   {4, 8},
                                                  {0, 7},  {-2, 3}, {1, 2.5}, {4.5, 3}};
  for (std::size_t j = 0; j < landmarks.size(); ++j)
    rec.truth_landmarks[static_cast<int>(j)] = landmarks[j];
  const double step_angle = 2.0 * core::kPi / 24.0;
  Eigen::Matrix3d Q;
  Q << 0.02 * 0.02, 0.0001, 0.0, 0.0001, 0.01 * 0.01, 0.00005, 0.0, 0.00005, 0.03 * 0.03;
  core::Pose2 truth = rec.start;
  int n = 0;
  for (int k = 0; k < poses; ++k) {
    core::Step step;
    step.t = k;
    for (std::size_t j = 0; j < landmarks.size(); ++j) {
      const Eigen::Vector2d d = landmarks[j] - truth.head<2>();
      const double c = std::cos(truth(2)), s = std::sin(truth(2));
      const Eigen::Vector2d r(c * d(0) + s * d(1), -s * d(0) + c * d(1));
      if (r.norm() > 4.5 || (k + static_cast<int>(j)) % 3 == 0) continue;
      core::Observation o;
      o.landmark_id = static_cast<int>(j);
      if (cartesian) {
        o.z = MeasVec(2);
        o.z << r(0) + 0.1 * pseudoNoise(n), r(1) + 0.1 * pseudoNoise(n + 1);
        o.R = MeasCov(2, 2);
        o.R << 0.01, 0.002, 0.002, 0.02;
      } else {
        o.z = MeasVec(2);
        o.z << r.norm() + 0.05 * pseudoNoise(n),
            core::wrapAngle(std::atan2(r(1), r(0)) + 0.03 * pseudoNoise(n + 1));
        o.R = MeasCov(2, 2);
        o.R << 0.05 * 0.05, 0.0, 0.0, 0.03 * 0.03;
      }
      n += 2;
      step.observations.push_back(o);
    }
    // A circle of radius 3.5 around (2.5, 3): 24 steps a loop.
    const Eigen::Vector3d motion(2.0 * 3.5 * std::sin(step_angle / 2), 0.0, step_angle);
    ControlVec o(3);
    o << motion(0) + 0.02 * pseudoNoise(n), 0.01 * pseudoNoise(n + 1),
        motion(2) + 0.03 * pseudoNoise(n + 2);
    n += 3;
    step.control = o;
    step.Q = Q;
    rec.steps.push_back(step);
    rec.truth.push_back(truth);
    const double c = std::cos(truth(2)), s = std::sin(truth(2));
    truth = core::Pose2(truth(0) + c * motion(0), truth(1) + s * motion(0),
                        core::wrapAngle(truth(2) + motion(2)));
  }
  return rec;
}

// ------------------------------------------------------------------------------------------
// The dense reference: iSAM 1.6's schedule on dense normal equations H delta = g, with every
// residual and Jacobian written out here.

class DenseIsam16 {
 public:
  DenseIsam16(int mod_batch, int mod_solve, bool cartesian, double pose0_sqrt_information = 100.0)
      : mod_batch_(mod_batch),
        mod_solve_(mod_solve),
        cartesian_(cartesian),
        s0_(pose0_sqrt_information) {}

  void reset(const core::Pose2& start) {
    vars_.clear();
    factors_.clear();
    lin_.resize(0);
    est_.resize(0);
    landmark_var_.clear();
    landmark_order_.clear();
    pose_var_.clear();
    const Eigen::Vector3d x0(start(0), start(1), core::wrapAngle(start(2)));
    pose_var_.push_back(addVar(x0));
    factors_.push_back(
        {Kind::kPrior, pose_var_.back(), -1, x0, s0_ * s0_ * Eigen::Matrix3d::Identity()});
  }

  void propagate(const ControlVec& o, const ControlCov& Q) {
    const Eigen::Vector3d xp = est_.segment<3>(vars_[pose_var_.back()].at);
    const double c = std::cos(xp(2)), s = std::sin(xp(2));
    const Eigen::Vector3d x(xp(0) + c * o(0) - s * o(1), xp(1) + s * o(0) + c * o(1),
                            core::wrapAngle(xp(2) + o(2)));
    const int prev = pose_var_.back();
    pose_var_.push_back(addVar(x));
    factors_.push_back({Kind::kOdometry, prev, pose_var_.back(), Eigen::Vector3d(o(0), o(1), o(2)),
                        Eigen::Matrix3d(Q).inverse()});
  }

  void observe(const core::Observation& obs) {
    const int pv = pose_var_.back();
    auto it = landmark_var_.find(obs.landmark_id);
    if (it == landmark_var_.end()) {
      // A new landmark at the pose's starting value (= its linearisation point) composed with
      // the measurement.
      const Eigen::Vector3d x = lin_.segment<3>(vars_[pv].at);
      const Eigen::Vector2d r = cartesian_ ? Eigen::Vector2d(obs.z(0), obs.z(1))
                                           : Eigen::Vector2d(obs.z(0) * std::cos(obs.z(1)),
                                                             obs.z(0) * std::sin(obs.z(1)));
      const double c = std::cos(x(2)), s = std::sin(x(2));
      const Eigen::Vector2d p(x(0) + c * r(0) - s * r(1), x(1) + s * r(0) + c * r(1));
      it = landmark_var_.emplace(obs.landmark_id, addVar(p)).first;
      landmark_order_.push_back(it->second);
    }
    factors_.push_back({cartesian_ ? Kind::kCartesian : Kind::kRangeBearing, pv, it->second,
                        Eigen::Vector2d(obs.z(0), obs.z(1)), Eigen::Matrix2d(obs.R).inverse()});
  }

  /// The end of step k: a batch step (relinearise at the estimate, one Gauss-Newton step), a
  /// solve of the stale system, or nothing.
  void endStep(int k) {
    if (k % mod_batch_ == 0) {
      lin_ = est_;
      est_ = plus(lin_, solve());
    } else if (k % mod_solve_ == 0) {
      est_ = plus(lin_, solve());
    }
  }

  /// H and g of every factor at its linearisation point lin_ (stale between batch steps).
  void normalEquations(const Eigen::VectorXd& at, Eigen::MatrixXd* H, Eigen::VectorXd* g) const {
    const int n = static_cast<int>(at.size());
    H->setZero(n, n);
    g->setZero(n);
    for (const Factor& f : factors_) {
      Eigen::VectorXd e;
      Eigen::MatrixXd Ja, Jb;
      linearize(f, at, &e, &Ja, &Jb);
      const int a = vars_[f.a].at, da = vars_[f.a].dim;
      H->block(a, a, da, da) += Ja.transpose() * f.info * Ja;
      g->segment(a, da) -= Ja.transpose() * f.info * e;
      if (f.b >= 0) {
        const int b = vars_[f.b].at, db = vars_[f.b].dim;
        H->block(b, b, db, db) += Jb.transpose() * f.info * Jb;
        H->block(a, b, da, db) += Ja.transpose() * f.info * Jb;
        H->block(b, a, db, da) += Jb.transpose() * f.info * Ja;
        g->segment(b, db) -= Jb.transpose() * f.info * e;
      }
    }
  }

  /// The MAP of the data so far: Gauss-Newton iterated to convergence from `x`.
  Eigen::VectorXd map(Eigen::VectorXd x) const {
    for (int it = 0; it < 50; ++it) {
      Eigen::MatrixXd H;
      Eigen::VectorXd g;
      normalEquations(x, &H, &g);
      const Eigen::VectorXd h = H.llt().solve(g);
      x = plus(x, h);
      if (h.lpNorm<Eigen::Infinity>() < 1e-13) break;
    }
    return x;
  }

  /// One Gauss-Newton step from `x` (every factor relinearised there).
  Eigen::VectorXd freshStep(const Eigen::VectorXd& x) const {
    Eigen::MatrixXd H;
    Eigen::VectorXd g;
    normalEquations(x, &H, &g);
    return plus(x, H.llt().solve(g));
  }

  /// The state layout [newest pose; landmarks in order of first sight] of a stacked vector.
  Eigen::VectorXd stateOf(const Eigen::VectorXd& x) const {
    Eigen::VectorXd s(3 + 2 * landmark_order_.size());
    s.head<3>() = x.segment<3>(vars_[pose_var_.back()].at);
    for (std::size_t j = 0; j < landmark_order_.size(); ++j)
      s.segment<2>(3 + 2 * j) = x.segment<2>(vars_[landmark_order_[j]].at);
    return s;
  }
  Eigen::VectorXd state() const { return stateOf(est_); }

  /// The marginal of [newest pose; landmarks]: those rows and columns of H^-1, H at lin_.
  Eigen::MatrixXd marginal() const {
    Eigen::MatrixXd H;
    Eigen::VectorXd g;
    normalEquations(lin_, &H, &g);
    std::vector<int> idx;
    for (int c = 0; c < 3; ++c) idx.push_back(vars_[pose_var_.back()].at + c);
    for (int v : landmark_order_)
      for (int c = 0; c < 2; ++c) idx.push_back(vars_[v].at + c);
    const int m = static_cast<int>(idx.size());
    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(H.rows(), m);
    for (int i = 0; i < m; ++i) E(idx[i], i) = 1.0;
    const Eigen::MatrixXd X = H.llt().solve(E);
    Eigen::MatrixXd S(m, m);
    for (int i = 0; i < m; ++i) S.row(i) = X.row(idx[i]);
    return S;
  }

  const Eigen::VectorXd& estimate() const { return est_; }
  const Eigen::VectorXd& linearizationPoint() const { return lin_; }

 private:
  enum class Kind { kPrior, kOdometry, kRangeBearing, kCartesian };
  struct Factor {
    Kind kind;
    int a, b;
    Eigen::VectorXd z;
    Eigen::MatrixXd info;
  };
  struct Var {
    int at, dim;
  };

  int addVar(const Eigen::VectorXd& x) {
    const int at = static_cast<int>(lin_.size());
    lin_.conservativeResize(at + x.size());
    est_.conservativeResize(at + x.size());
    lin_.segment(at, x.size()) = x;
    est_.segment(at, x.size()) = x;
    vars_.push_back({at, static_cast<int>(x.size())});
    return static_cast<int>(vars_.size()) - 1;
  }

  Eigen::VectorXd plus(const Eigen::VectorXd& x, const Eigen::VectorXd& h) const {
    Eigen::VectorXd y = x + h;
    for (int v : pose_var_) y(vars_[v].at + 2) = core::wrapAngle(y(vars_[v].at + 2));
    return y;
  }

  Eigen::VectorXd solve() const {
    Eigen::MatrixXd H;
    Eigen::VectorXd g;
    normalEquations(lin_, &H, &g);
    return H.llt().solve(g);
  }

  /// Residual e (prediction - measurement, angles wrapped) and Jacobians of factor f at `at`.
  void linearize(const Factor& f, const Eigen::VectorXd& at, Eigen::VectorXd* e,
                 Eigen::MatrixXd* Ja, Eigen::MatrixXd* Jb) const {
    const Eigen::Vector3d xa = at.segment<3>(vars_[f.a].at);
    const double c = std::cos(xa(2)), s = std::sin(xa(2));
    Eigen::Matrix2d Ct;  // C(phi)^T
    Ct << c, s, -s, c;
    Eigen::Matrix2d dCt;  // d C(phi)^T / d phi
    dCt << -s, c, -c, -s;
    switch (f.kind) {
      case Kind::kPrior:
        *e = xa - f.z;
        (*e)(2) = core::wrapAngle((*e)(2));
        *Ja = Eigen::Matrix3d::Identity();
        return;
      case Kind::kOdometry: {
        const Eigen::Vector3d xb = at.segment<3>(vars_[f.b].at);
        const Eigen::Vector2d dp = xb.head<2>() - xa.head<2>();
        *e = Eigen::Vector3d::Zero();
        e->head<2>() = Ct * dp - f.z.head<2>();
        (*e)(2) = core::wrapAngle(xb(2) - xa(2) - f.z(2));
        *Ja = Eigen::Matrix3d::Zero();
        Ja->topLeftCorner<2, 2>() = -Ct;
        Ja->block<2, 1>(0, 2) = dCt * dp;
        (*Ja)(2, 2) = -1.0;
        *Jb = Eigen::Matrix3d::Identity();
        Jb->topLeftCorner<2, 2>() = Ct;
        return;
      }
      case Kind::kRangeBearing:
      case Kind::kCartesian: {
        const Eigen::Vector2d pl = at.segment<2>(vars_[f.b].at);
        const Eigen::Vector2d d = pl - xa.head<2>();
        const Eigen::Vector2d r = Ct * d;
        Eigen::Matrix<double, 2, 3> dr_dx;
        dr_dx.leftCols<2>() = -Ct;
        dr_dx.col(2) = dCt * d;
        Eigen::Matrix2d dh_dr = Eigen::Matrix2d::Identity();
        *e = r - f.z;
        if (f.kind == Kind::kRangeBearing) {
          const double rho = r.norm();
          *e = Eigen::Vector2d(rho - f.z(0), core::wrapAngle(std::atan2(r(1), r(0)) - f.z(1)));
          dh_dr << r(0) / rho, r(1) / rho, -r(1) / (rho * rho), r(0) / (rho * rho);
        }
        *Ja = dh_dr * dr_dx;
        *Jb = dh_dr * Ct;
        return;
      }
    }
  }

  int mod_batch_, mod_solve_;
  bool cartesian_;
  double s0_;
  std::vector<Var> vars_;
  std::vector<Factor> factors_;
  Eigen::VectorXd lin_, est_;
  std::vector<int> pose_var_, landmark_order_;
  std::map<int, int> landmark_var_;
};

/// Runs `est` and the dense reference side by side over `rec`, calling `check(k, dense)` after
/// every step with the estimator's state at k.
template <class Check>
inline void runSideBySide(const core::Recording& rec, batch::Isam16* est, DenseIsam16* dense,
                          const Check& check) {
  dense->reset(rec.start);
  replay::replay(rec, *est, [&](int k, const estimators::SlamState& s) {
    if (k > 0) dense->propagate(rec.steps[k - 1].control, rec.steps[k - 1].Q);
    for (const core::Observation& o : rec.steps[k].observations) dense->observe(o);
    dense->endStep(k);
    check(k, s, *dense);
  });
}

inline std::string scientific(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2e", x);
  return buf;
}

inline double maxAbs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

/// The estimator's state as a vector (the dense reference's stateOf layout), headings unwrapped
/// against the reference.
inline Eigen::VectorXd stateVector(const estimators::SlamState& s) { return s.mean(); }

inline double stateGap(const estimators::SlamState& s, const Eigen::VectorXd& ref) {
  Eigen::VectorXd d = stateVector(s) - ref;
  d(2) = core::wrapAngle(d(2));
  return d.lpNorm<Eigen::Infinity>();
}

}  // namespace
}  // namespace ocslam
