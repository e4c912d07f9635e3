#pragma once
// Range-bearing measurement: z = [|r|, atan2(r_y, r_x)], r = C(phi)^T (p_L - p_R), bearing in
// (-pi, pi] (docs/conventions.md, "Angles and wrapping").

#include "ocslam/core/measurement_model.h"

namespace ocslam::models {

class RangeBearingModel final : public core::MeasurementModel {
 public:
  std::string name() const override { return "range-bearing"; }
  int dim() const override { return 2; }
  bool isAngle(int i) const override { return i == 1; }
  MeasVec fromRelative(const Eigen::Vector2d& r) const override;
  MeasJacRel jacobianRelative(const Eigen::Vector2d& r) const override;
  bool invertible() const override { return true; }
  Eigen::Vector2d toRelative(const MeasVec& z) const override;
};

/// Relative (Cartesian) position measurement: z = r (the Victoria Park graph's LANDMARK lines).
class CartesianModel final : public core::MeasurementModel {
 public:
  std::string name() const override { return "cartesian"; }
  int dim() const override { return 2; }
  bool isAngle(int) const override { return false; }
  MeasVec fromRelative(const Eigen::Vector2d& r) const override { return r; }
  MeasJacRel jacobianRelative(const Eigen::Vector2d&) const override {
    return Eigen::Matrix2d::Identity();
  }
  bool invertible() const override { return true; }
  Eigen::Vector2d toRelative(const MeasVec& z) const override { return z; }
};

/// Bearing-only measurement: z = atan2(r_y, r_x). Not invertible from one measurement.
class BearingOnlyModel final : public core::MeasurementModel {
 public:
  std::string name() const override { return "bearing-only"; }
  int dim() const override { return 1; }
  bool isAngle(int) const override { return true; }
  MeasVec fromRelative(const Eigen::Vector2d& r) const override;
  MeasJacRel jacobianRelative(const Eigen::Vector2d& r) const override;
  bool invertible() const override { return false; }
  Eigen::Vector2d toRelative(const MeasVec& z) const override;
};

}  // namespace ocslam::models
