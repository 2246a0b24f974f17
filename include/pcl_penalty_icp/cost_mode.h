/**
 * \file cost_mode.h
 * \brief How a correspondence enters the registration cost (Babin et al., FSR 2019,
 *        eq. 3 and 7); its own header so that configurations name it without the
 *        estimator template.
 */
#pragma once

namespace pcl_penalty_icp {

/** \brief How a correspondence enters the cost. */
enum class CostMode {
  PointToPlane,    ///< eq. 7: s (e^T n1)^2, n1 = smallest eigenvector (or point normal)
  PointToGaussian, ///< eq. 3: sum_i (e^T n_i)^2 / l_i of the target Gaussian
  GaussianToGaussian ///< eq. 3 with W = Sigma_q + R Sigma_p R^T
};

} // namespace pcl_penalty_icp
