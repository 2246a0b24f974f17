/**
 * \file weighting.h
 * \brief How the point term and the penalties of the registration cost are weighted
 *        against each other: the paper's normalised eq. 4 / eq. 7, or weights that
 *        carry the information the registration really has (issue #13).
 */
#pragma once

#include <string>

namespace pcl_penalty_icp {

/** \brief The weighting of the point term against the penalties.
 *
 * Paper (Babin et al., FSR 2019, eq. 4 / eq. 7):
 * \f[ J = \frac{s}{M}\sum_m w_m (e_m^T n_{1,m})^2
 *         + \frac{1}{K}\sum_k e_k^T W_k^{-1} e_k \f]
 * The 1/M makes the whole point term weigh as one observation whose sigma is the plane
 * thickness, however many points match, and the 1/K makes all penalties together weigh
 * as one: a 2 cm GNSS fix then weighs as much as the whole scan.
 *
 * Information: every correspondence weighs with its own variance, the penalties with
 * their covariances, both summed, and the point term is deflated by N_eff / M for the
 * correlation of neighbouring correspondences (see InformationWeighting):
 * \f[ J = \frac{N_{eff}}{M}\sum_m w_m \frac{(e_m^T n_{1,m})^2}{l_{1,m} + \sigma_r^2}
 *         + \sum_k e_k^T W_k^{-1} e_k \f]
 * Its Gauss-Newton Hessian is the information matrix of the pose. */
enum class Weighting {
  Information, ///< sums weighted by each term's own variance, deflated point term
  Paper        ///< eq. 4 / eq. 7: (s/M) sum + (1/K) sum (the library default)
};

/** \brief "information" or "paper" (case-insensitive); throws std::invalid_argument
 * naming the accepted values otherwise. */
Weighting parseWeighting(const std::string& name);

/** \brief "information" or "paper". */
std::string toString(Weighting weighting);

/** \brief The noise model of Weighting::Information. */
struct InformationWeighting
{
  /** \brief m, 1-sigma range noise of a lidar return (HDL/VLP class: ~2 cm). It is
   * the scan point's own noise, added to the target's: a point-to-plane
   * correspondence has variance l_1 + range_sigma^2 (l_1 the target Gaussian's
   * smallest eigenvalue, the plane-thickness variance), a point-to-Gaussian one
   * covariance Sigma_q + range_sigma^2 I. */
  double range_sigma = 0.02;
  /** \brief m: correspondences whose target points fall in one cell of this size
   * (integer keys floor(q / L)) count as one independent observation: neighbouring
   * correspondences share the same map Gaussians' errors and the map's own
   * registration error. The point term is multiplied by N_eff / M, N_eff the number of
   * distinct cells among the M correspondences used. <= 0: no deflation (every
   * correspondence independent, N_eff = M). */
  double correlation_length = 1.5;
  /** \brief m: the smallest 1-sigma the registration's translation can have. Errors
   * that every correspondence shares (the map's own blur and drift, residual motion
   * distortion, the voxel grids) bound the precision of a whole registration, however
   * many independent returns it has: the point term is scaled down so that its best
   * constrained translation direction has at most 1 / registration_sigma^2 of
   * information, keeping the ratios between directions (a degenerate direction stays
   * free). 0: no floor. */
  double registration_sigma = 0.0;

  /** \brief Throws std::invalid_argument naming the field unless range_sigma is
   * finite, > 0 and <= 10 m, correlation_length is finite and <= 1000 m and
   * registration_sigma is finite, >= 0 and <= 10 m. */
  void validate() const;
};

} // namespace pcl_penalty_icp
