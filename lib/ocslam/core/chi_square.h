#pragma once
// Chi-square distribution helpers: the gate threshold of the Mahalanobis test and the NEES
// acceptance bands (Bar-Shalom et al., Estimation with Applications, ch. 5).

namespace ocslam::core {

/// P(X <= x) for X ~ chi-square with `dof` degrees of freedom.
double chiSquareCdf(double x, double dof);
/// The p-quantile of chi-square(dof), found by bisection on chiSquareCdf (|error| < 1e-10).
double chiSquareQuantile(double p, double dof);

}  // namespace ocslam::core
