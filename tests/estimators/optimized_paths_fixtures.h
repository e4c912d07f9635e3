#pragma once
// The helpers shared by the tiers of optimized_paths_*test.cpp (tests/README.md).

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <functional>
#include <map>
#include <optional>
#include <random>

#include "linearization_points.h"
#include "ocslam/estimators/constant_size_ukf.h"
#include "ocslam/estimators/full_state_ukf.h"
#include "ocslam/estimators/slam_state.h"
#include "ocslam/io/victoria_park_isam.h"
#include "ocslam/registry/estimator_registry.h"
#include "ocslam/sim/simulator.h"
#include "test_support.h"
namespace ocslam {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kTol = 1e-9;

inline double maxAbs(const MatrixXd& A) { return A.size() ? A.cwiseAbs().maxCoeff() : 0.0; }

/// max |A - B| <= 1e-9 (1 + max |B|).
inline ::testing::AssertionResult near(const MatrixXd& A, const MatrixXd& B) {
  if (A.rows() != B.rows() || A.cols() != B.cols())
    return ::testing::AssertionFailure()
           << "size " << A.rows() << "x" << A.cols() << " vs " << B.rows() << "x" << B.cols();
  const double d = maxAbs(A - B), tol = kTol * (1.0 + maxAbs(B));
  if (d <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "max difference " << d << " > " << tol;
}

/// max |A - B| <= 1e-12 (1 + max |B|): for quantities computed by the same formula from the
/// same inputs, where only the order of a few roundings can differ.
inline ::testing::AssertionResult nearTight(const MatrixXd& A, const MatrixXd& B) {
  const double d = maxAbs(A - B), tol = 1e-12 * (1.0 + maxAbs(B));
  if (A.rows() == B.rows() && A.cols() == B.cols() && d <= tol)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "max difference " << d << " > " << tol << "\n"
                                       << A << "\nvs\n"
                                       << B;
}

inline double wrapped(double a) { return core::wrapAngle(a); }

// ------------------------------------------------------------------------------------------
// Textbook unscented transform: sigma points from the Cholesky factor of (n + kappa) P with
// n + kappa = 3, weights kappa / 3 and 1 / 6, sums over the points one by one.

struct Ut {
  VectorXd y_bar;
  MatrixXd Pyy, Pyx;
};

inline Ut textbookUt(const VectorXd& mean, const MatrixXd& Pxx,
                     const std::function<VectorXd(const VectorXd&)>& f,
                     const std::vector<int>& angles) {
  const int n = static_cast<int>(mean.size());
  const double scale = 3.0, w0 = (scale - n) / scale, wi = 1.0 / (2.0 * scale);
  const MatrixXd L = (scale * Pxx).llt().matrixL();
  std::vector<VectorXd> X = {mean};
  for (int i = 0; i < n; ++i) X.push_back(mean + L.col(i));
  for (int i = 0; i < n; ++i) X.push_back(mean - L.col(i));
  std::vector<VectorXd> Y;
  for (const VectorXd& x : X) Y.push_back(f(x));
  for (std::size_t i = 1; i < Y.size(); ++i)
    for (int r : angles) Y[i](r) = Y[0](r) + wrapped(Y[i](r) - Y[0](r));
  Ut ut;
  ut.y_bar = VectorXd::Zero(Y[0].size());
  for (std::size_t i = 0; i < Y.size(); ++i) ut.y_bar += (i == 0 ? w0 : wi) * Y[i];
  ut.Pyy = MatrixXd::Zero(Y[0].size(), Y[0].size());
  ut.Pyx = MatrixXd::Zero(Y[0].size(), n);
  for (std::size_t i = 0; i < Y.size(); ++i) {
    const double w = i == 0 ? w0 : wi;
    ut.Pyy += w * (Y[i] - ut.y_bar) * (Y[i] - ut.y_bar).transpose();
    ut.Pyx += w * (Y[i] - ut.y_bar) * (X[i] - mean).transpose();
  }
  return ut;
}

inline std::vector<int> angleRows(const core::MeasurementModel& model) {
  std::vector<int> rows;
  for (int r = 0; r < model.dim(); ++r)
    if (model.isAngle(r)) rows.push_back(r);
  return rows;
}

// ------------------------------------------------------------------------------------------
// Every constant-size estimator, step by step, against the dense textbook step from the same
// prior state and the Jacobians the estimator logged. The EKFs' logged Jacobians are checked
// first against the linearisation points of their rules, computed here from the estimates
// (tests/linearization_points.h), so a wrong Std/Ideal/FEJ/OC point fails here and not only
// in the observability tests.

struct Snapshot {
  VectorXd x;
  MatrixXd P;
};

inline Snapshot snap(const estimators::Estimator& e) { return {e.state().mean(), e.state().cov()}; }

class Oracle {
 public:
  Oracle(const core::Recording& rec, estimators::Estimator& est) : rec_(rec), est_(est) {
    ukf_ = est.name().find("ukf") != std::string::npos;
    if (!ukf_) points_.emplace(est.name(), rec);
  }

  void run() {
    est_.reset(rec_);
    for (std::size_t k = 0; k < rec_.steps.size(); ++k) {
      const core::Step& step = rec_.steps[k];
      if (k > 0) {
        std::vector<int> ids;
        for (const auto& o : step.observations) ids.push_back(o.landmark_id);
        const core::Step& prev = rec_.steps[k - 1];
        checkPropagation(prev.control, prev.Q, step.t - prev.t, ids);
        if (::testing::Test::HasFailure()) return;
      }
      for (const auto& obs : step.observations) {
        checkObservation(obs);
        if (::testing::Test::HasFailure()) return;
      }
    }
    EXPECT_GT(updates_, 0);
    EXPECT_GT(initializations_, 0);
    if (!ukf_) {
      EXPECT_EQ(points_checked_, updates_ + initializations_ + propagations_);
    }
  }

 private:
  void checkPropagation(const ControlVec& o, const ControlCov& Q, double dt,
                        const std::vector<int>& ids) {
    const Snapshot before = snap(est_);
    const estimators::SlamState posterior = est_.state();
    const int k = est_.step();
    est_.setUpcomingLandmarkIds(ids);
    est_.propagate(o, Q, dt);
    const estimators::JacobianRecord& rec = est_.jacobianLog().back();
    ASSERT_TRUE(rec.propagation);
    ++propagations_;
    if (points_) {
      const Eigen::Matrix3d Phi = points_->propagation(k, posterior, est_.state().robot(), ids);
      EXPECT_TRUE(nearTight(rec.Phi_R, Phi)) << where() << "Phi_R at the rule's points";
      ++points_checked_;
    }
    const int n = static_cast<int>(before.x.size());
    const core::Pose2 x_R = before.x.head<3>();
    core::Pose2 x_new;
    Eigen::Matrix3d P_RR;
    if (ukf_) {
      const int no = static_cast<int>(o.size());
      VectorXd mean(3 + no);
      mean << x_R, o;
      MatrixXd Pxx = MatrixXd::Zero(3 + no, 3 + no);
      Pxx.topLeftCorner(3, 3) = before.P.topLeftCorner(3, 3);
      Pxx.bottomRightCorner(no, no) = Q;
      const Ut ut =
          textbookUt(mean, Pxx,
                     [&](const VectorXd& v) -> VectorXd {
                       return rec_.motion->propagate(v.head<3>(), ControlVec(v.tail(no)), dt);
                     },
                     {2});
      x_new = ut.y_bar;
      x_new(2) = wrapped(x_new(2));
      P_RR = ut.Pyy;
      const MatrixXd A = ut.Pyx * Pxx.inverse();  // (31)
      EXPECT_TRUE(near(rec.Phi_R, A.leftCols(3))) << where() << "Phi_R";
    } else {
      x_new = rec_.motion->propagate(x_R, o, dt);
      // The Ideal-EKF evaluates G at the true heading, the others at the estimate.
      const double phi_G = est_.needsTruth() ? rec_.truth.at(k)(2) : x_R(2);
      const ControlJac G = rec_.motion->noiseJacobian(phi_G, o, dt);
      P_RR = rec.Phi_R * before.P.topLeftCorner<3, 3>() * rec.Phi_R.transpose() +
             G * Q * G.transpose();
    }
    MatrixXd F = MatrixXd::Identity(n, n);
    F.topLeftCorner(3, 3) = rec.Phi_R;
    MatrixXd P = F * before.P * F.transpose();  // (32) with the full Phi
    P.topLeftCorner(3, 3) = 0.5 * (P_RR + P_RR.transpose());
    VectorXd x = before.x;
    x.head<3>() = x_new;
    compare(x, P, "propagation");
  }

  void checkObservation(const core::Observation& obs) {
    const Snapshot before = snap(est_);
    const int n = static_cast<int>(before.x.size());
    const int slot = est_.state().slotOf(obs.landmark_id);
    const core::Pose2 x_R = before.x.head<3>();
    const core::MeasurementModel& h = *rec_.measurement;
    const int m = h.dim();
    // The OC-UKF's U before the update (65).
    Eigen::Matrix<double, 5, 3> U = Eigen::Matrix<double, 5, 3>::Zero();
    bool constrained = false;
    if (const auto* ukf = dynamic_cast<const estimators::ConstantSizeUkf*>(&est_)) {
      constrained = ukf->policy() == estimators::RegressionPolicy::kObservabilityConstrained &&
                    ukf->nullspaceInitialized() && slot >= 0;
      if (constrained) {
        U.topRows<3>() = ukf->propagatedRobotNullspace();
        U.bottomRows<2>() = ukf->landmarkNullspace(slot);
      }
    }
    const int k = est_.step();
    std::optional<testing::MeasurementPoint> point;
    if (points_ && slot >= 0) point = points_->update(k, est_.state(), obs.landmark_id);
    const estimators::ObservationOutcome outcome = est_.observe(obs);
    const estimators::JacobianRecord& rec = est_.jacobianLog().back();
    if (points_ && slot < 0)
      point = points_->initialization(k, x_R, obs.landmark_id,
                                      est_.state().landmark(est_.state().slotOf(obs.landmark_id)));
    if (point) {
      MeasJacRobot H_R;
      MeasJacLandmark H_L;
      h.jacobians(point->phi, point->dp, &H_R, &H_L);
      EXPECT_TRUE(nearTight(rec.H_R, H_R)) << where() << "H_R at the rule's point";
      EXPECT_TRUE(nearTight(rec.H_L, H_L)) << where() << "H_L at the rule's point";
      ++points_checked_;
    }

    if (slot < 0) {  // initialisation (42)-(51)
      ASSERT_EQ(outcome, estimators::ObservationOutcome::kInitialized) << where();
      ASSERT_TRUE(rec.initialization);
      Eigen::Vector2d p_L;
      Eigen::Matrix<double, 2, 3> A_x;
      Eigen::Matrix2d P_LL;
      const Eigen::Matrix3d P_RR = before.P.topLeftCorner<3, 3>();
      if (ukf_) {
        VectorXd mean(3 + m);
        mean << x_R, obs.z;
        MatrixXd Pxx = MatrixXd::Zero(3 + m, 3 + m);
        Pxx.topLeftCorner(3, 3) = P_RR;
        Pxx.bottomRightCorner(m, m) = obs.R;
        const Ut ut = textbookUt(mean, Pxx,
                                 [&](const VectorXd& v) -> VectorXd {
                                   return h.inverse(v.head<3>(), MeasVec(v.tail(m)));
                                 },
                                 {});
        const MatrixXd A = ut.Pyx * Pxx.inverse();  // (47)
        p_L = ut.y_bar;
        A_x = A.leftCols(3);
        P_LL = ut.Pyy;
      } else {
        p_L = h.inverse(x_R, obs.z);
        const Eigen::Matrix2d HLi = Eigen::Matrix2d(rec.H_L).inverse();
        A_x = -HLi * rec.H_R;
        P_LL = HLi * (rec.H_R * P_RR * rec.H_R.transpose() + MatrixXd(obs.R)) * HLi.transpose();
      }
      MatrixXd A = MatrixXd::Zero(2, n);  // [A_x 0]
      A.leftCols(3) = A_x;
      MatrixXd P(n + 2, n + 2);
      P.topLeftCorner(n, n) = before.P;
      P.topRightCorner(n, 2) = before.P * A.transpose();
      P.bottomLeftCorner(2, n) = A * before.P;
      P.bottomRightCorner(2, 2) = 0.5 * (P_LL + P_LL.transpose());
      VectorXd x(n + 2);
      x << before.x, p_L;
      ++initializations_;
      compare(x, P, "initialisation");
      return;
    }

    // Update (21)-(24) with the dense m x n H.
    ASSERT_EQ(outcome, estimators::ObservationOutcome::kUpdated) << where();
    ASSERT_FALSE(rec.propagation);
    ASSERT_EQ(rec.slot, slot);
    const int li = estimators::SlamState::index(slot);
    MatrixXd H = MatrixXd::Zero(m, n);
    H.leftCols(3) = rec.H_R;
    H.middleCols(li, 2) = rec.H_L;
    MeasVec z_hat;
    MatrixXd S;
    if (ukf_) {
      VectorXd mean(5);
      mean << x_R, before.x.segment<2>(li);
      MatrixXd Pxx(5, 5);
      const std::vector<int> idx = {0, 1, 2, li, li + 1};
      for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j) Pxx(i, j) = before.P(idx[i], idx[j]);
      const Ut ut = textbookUt(
          mean, Pxx,
          [&](const VectorXd& v) -> VectorXd {
            return h.predict(v.head<3>(), Eigen::Vector2d(v.tail<2>()));
          },
          angleRows(h));
      MatrixXd A1;
      if (constrained) {
        // (63)-(64) in long double: the two inverses are ill-conditioned enough that a double
        // evaluation of the formula is itself off by more than 1e-9 at some steps.
        using MatL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
        const MatL Ul = U.cast<long double>(), Pl = Pxx.cast<long double>();
        const MatL proj =
            MatL::Identity(5, 5) - Ul * (Ul.transpose() * Ul).inverse() * Ul.transpose();
        const MatL L = proj.topRows(2);
        const MatL A1l =
            ut.Pyx.cast<long double>() * L.transpose() * (L * Pl * L.transpose()).inverse() * L;
        A1 = A1l.cast<double>();
      } else {
        A1 = ut.Pyx * Pxx.inverse();  // (39)
      }
      MatrixXd logged(m, 5);
      logged << rec.H_R, rec.H_L;
      EXPECT_TRUE(near(logged, A1)) << where() << "inferred H";
      z_hat = ut.y_bar;
      for (int r : angleRows(h)) z_hat(r) = wrapped(z_hat(r));
      S = ut.Pyy + MatrixXd(obs.R);
    } else {
      z_hat = h.predict(x_R, before.x.segment<2>(li));
      S = H * before.P * H.transpose() + MatrixXd(obs.R);
    }
    const MeasVec nu = h.difference(obs.z, z_hat);
    const MatrixXd K = before.P * H.transpose() * S.inverse();
    VectorXd x = before.x + K * VectorXd(nu);
    x(2) = wrapped(x(2));
    const MatrixXd P = before.P - K * S * K.transpose();
    ++updates_;
    compare(x, 0.5 * (P + P.transpose()), "update");
  }

  void compare(const VectorXd& x, const MatrixXd& P, const char* what) {
    const Snapshot after = snap(est_);
    EXPECT_TRUE(near(after.x, x)) << where() << what << " mean";
    EXPECT_TRUE(near(after.P, P)) << where() << what << " covariance";
    EXPECT_EQ(maxAbs(after.P - after.P.transpose()), 0.0) << where() << what << " symmetry";
  }

  std::string where() const { return est_.name() + " step " + std::to_string(est_.step()) + ": "; }

  const core::Recording& rec_;
  estimators::Estimator& est_;
  bool ukf_ = false;
  std::optional<testing::LinearizationPoints> points_;  ///< the EKFs' rules
  int updates_ = 0, initializations_ = 0, propagations_ = 0, points_checked_ = 0;
};

class EveryConstantSizeEstimator : public ::testing::TestWithParam<std::string> {};

/// The estimators of the shared constant-size loop (estimators::LandmarkFilter).
inline std::vector<std::string> constantSizeEstimators() {
  std::vector<std::string> names;
  for (const registry::EstimatorDescriptor& d : registry::estimatorDescriptors())
    if (d.constant_size) names.push_back(d.name);
  return names;
}

// ------------------------------------------------------------------------------------------
// Whole runs: a textbook dense Std-EKF and a textbook full-state UKF against the estimators.

/// Std-EKF with a dense n x n Phi and a dense m x n H at every step.
class TextbookEkf {
 public:
  explicit TextbookEkf(const core::Recording& rec) : rec_(rec) {
    x_ = rec.start;
    x_(2) = wrapped(x_(2));
    P_ = rec.start_cov;
  }
  void propagate(const ControlVec& o, const ControlCov& Q, double dt) {
    const int n = static_cast<int>(x_.size());
    const core::Pose2 xr = x_.head<3>();
    const core::Pose2 xn = rec_.motion->propagate(xr, o, dt);
    MatrixXd F = MatrixXd::Identity(n, n);
    F.topLeftCorner(3, 3) = core::MotionModel::robotJacobian(xr.head<2>(), xn.head<2>());
    MatrixXd G = MatrixXd::Zero(n, o.size());
    G.topRows(3) = rec_.motion->noiseJacobian(xr(2), o, dt);
    P_ = F * P_ * F.transpose() + G * MatrixXd(Q) * G.transpose();
    P_ = 0.5 * (P_ + P_.transpose());
    x_.head<3>() = xn;
  }
  void observe(const core::Observation& obs) {
    const core::MeasurementModel& h = *rec_.measurement;
    const int n = static_cast<int>(x_.size());
    const core::Pose2 xr = x_.head<3>();
    MeasJacRobot H_R;
    MeasJacLandmark H_L;
    const auto it = slot_.find(obs.landmark_id);
    if (it == slot_.end()) {
      const Eigen::Vector2d p = h.inverse(xr, obs.z);
      h.jacobians(xr(2), p - xr.head<2>(), &H_R, &H_L);
      const Eigen::Matrix2d HLi = Eigen::Matrix2d(H_L).inverse();
      MatrixXd A = MatrixXd::Zero(2, n);
      A.leftCols(3) = -HLi * H_R;
      const Eigen::Matrix2d P_LL =
          HLi * (H_R * P_.topLeftCorner(3, 3) * H_R.transpose() + MatrixXd(obs.R)) *
          HLi.transpose();
      MatrixXd P(n + 2, n + 2);
      P << P_, P_ * A.transpose(), A * P_, 0.5 * (P_LL + P_LL.transpose());
      P_ = P;
      x_.conservativeResize(n + 2);
      x_.tail<2>() = p;
      slot_[obs.landmark_id] = n;
      return;
    }
    const int li = it->second;
    const Eigen::Vector2d p = x_.segment<2>(li);
    h.jacobians(xr(2), p - xr.head<2>(), &H_R, &H_L);
    MatrixXd H = MatrixXd::Zero(h.dim(), n);
    H.leftCols(3) = H_R;
    H.middleCols(li, 2) = H_L;
    const MatrixXd S = H * P_ * H.transpose() + MatrixXd(obs.R);
    const MatrixXd K = P_ * H.transpose() * S.inverse();
    x_ += K * VectorXd(h.difference(obs.z, h.predict(xr, p)));
    x_(2) = wrapped(x_(2));
    P_ = P_ - K * S * K.transpose();
    P_ = 0.5 * (P_ + P_.transpose());
  }
  const VectorXd& x() const { return x_; }
  const MatrixXd& P() const { return P_; }

 private:
  const core::Recording& rec_;
  VectorXd x_;
  MatrixXd P_;
  std::map<int, int> slot_;
};

template <class Reference>
void compareWholeRun(const core::Recording& rec, const std::string& name) {
  auto est = registry::makeEstimator(name, {});
  est->reset(rec);
  Reference ref(rec);
  for (std::size_t k = 0; k < rec.steps.size(); ++k) {
    const core::Step& step = rec.steps[k];
    if (k > 0) {
      std::vector<int> ids;
      for (const auto& o : step.observations) ids.push_back(o.landmark_id);
      const core::Step& prev = rec.steps[k - 1];
      est->setUpcomingLandmarkIds(ids);
      est->propagate(prev.control, prev.Q, step.t - prev.t);
      ref.propagate(prev.control, prev.Q, step.t - prev.t);
    }
    for (const auto& obs : step.observations) {
      est->observe(obs);
      ref.observe(obs);
    }
    ASSERT_TRUE(near(est->state().mean(), ref.x())) << name << " step " << k << " mean";
    ASSERT_TRUE(near(est->state().cov(), ref.P())) << name << " step " << k << " covariance";
  }
  EXPECT_EQ(est->state().landmarkCount(), static_cast<int>(rec.landmarkCount()));
}
}  // namespace

}  // namespace ocslam
