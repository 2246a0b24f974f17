/**
 * \file robust_kernel.h
 * \brief M-estimator weights w for the point term of eq. 7 (iteratively reweighted
 *        least squares). Babin, Giguère, Pomerleau (ICRA 2019) compare these kernels.
 */
#pragma once

#include <string>
#include <vector>

namespace pcl_penalty_icp {

enum class RobustKernelType {
  None,         ///< w = 1 (plain least squares; the PCL default)
  Huber,        ///< w = 1 if r <= k, else k / r
  Cauchy,       ///< w = 1 / (1 + (r/k)^2)
  GemanMcClure, ///< w = 1 / (1 + (r/k)^2)^2
  Welsch        ///< w = exp(-(r/k)^2)
};

/** \brief A kernel type and its scale k.
 *
 * The residual r the kernel sees is dimensionless: the correspondence's residual in
 * units of its own standard deviation (sqrt(s) |e^T n_1| in point-to-plane mode,
 * |e^T n_1| / sqrt(l_1 + sigma_r^2) under Weighting::Information, sqrt(e^T W^-1 e) in
 * the Gaussian modes). */
struct RobustKernel
{
  RobustKernelType type = RobustKernelType::None;
  double scale = 3.0;
  /// true: in each estimate the scale is multiplied by the robust spread of that
  /// estimate's residuals when it exceeds 1 (robustSpread): while the pose is still
  /// farther off than the residuals' own noise, every residual carries the pose error
  /// and a kernel of a few sigmas would treat the inliers as outliers (a narrow
  /// basin); at convergence the spread is ~1 and the kernel is `scale`. The robust
  /// objective then changes its kernel between iterations, so the objective-rise rule
  /// (setStopWhenObjectiveRises) compares unlike values while the scale changes.
  bool adaptive_scale = false;

  /** \brief IRLS weight w(r) = rho'(r) / r, in [0, 1]. */
  double weight(double r) const;
  /** \brief The kernel's cost rho(r) (rho(r) ~ r^2 / 2 for small r). */
  double rho(double r) const;
};

/** \brief The robust spread of dimensionless residuals `r` (reordered): 1.4826 x their
 * median for 1-D residuals (`dof` 1: the point-to-plane distance, |N(0, 1)| has median
 * 0.6745), median / 1.538 for Mahalanobis norms of 3-D residuals (`dof` 3: chi with 3
 * degrees of freedom). ~1 when the residuals are the model's noise; 0 when `r` is
 * empty. */
double robustSpread(std::vector<double>& r, int dof);

/** \brief "none", "huber", "cauchy", "geman-mcclure" (or "gm"), "welsch"
 * (case-insensitive); throws std::invalid_argument otherwise. */
RobustKernelType parseRobustKernelType(const std::string& name);

std::string toString(RobustKernelType type);

} // namespace pcl_penalty_icp
