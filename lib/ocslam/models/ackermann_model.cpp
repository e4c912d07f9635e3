#include "ocslam/models/ackermann_model.h"

#include <cmath>

namespace ocslam::models {

double AckermannModel::centreSpeed(double ve, double alpha) const {
  return ve / (1.0 - std::tan(alpha) * p_.H / p_.L);
}

core::BodyIncrement AckermannModel::increment(const ControlVec& o, double dt) const {
  const double tan_alpha = std::tan(o(1));
  const double vc = centreSpeed(o(0), o(1));
  const double w = vc / p_.L * tan_alpha;
  core::BodyIncrement inc;
  inc.d = dt * Eigen::Vector2d(vc - w * p_.b, w * p_.a);
  inc.dphi = dt * w;
  return inc;
}

ControlJac AckermannModel::incrementJacobian(const ControlVec& o, double dt) const {
  const double ve = o(0);
  const double tan_alpha = std::tan(o(1));
  const double dtan_dalpha = 1.0 + tan_alpha * tan_alpha;  // sec^2(alpha)
  const double k = 1.0 - tan_alpha * p_.H / p_.L;          // vc = ve / k
  const double vc = ve / k;

  // vc and w = vc tan(alpha) / L as functions of (ve, alpha).
  const double dvc_dve = 1.0 / k;
  const double dvc_dalpha = ve * (p_.H / p_.L) * dtan_dalpha / (k * k);
  const double dw_dve = dvc_dve * tan_alpha / p_.L;
  const double dw_dalpha = (dvc_dalpha * tan_alpha + vc * dtan_dalpha) / p_.L;

  ControlJac D(3, 2);
  D << dt * (dvc_dve - p_.b * dw_dve), dt * (dvc_dalpha - p_.b * dw_dalpha),  // d_x
      dt * p_.a * dw_dve, dt * p_.a * dw_dalpha,                              // d_y
      dt * dw_dve, dt * dw_dalpha;                                            // dphi
  return D;
}

}  // namespace ocslam::models
