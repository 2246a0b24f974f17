/**
 * \file penalty.h
 * \brief Penalty correspondences (Babin et al., FSR 2019, eq. 4-7): extra point pairs
 *        with known association and their own covariance, appended to the ICP least
 *        squares, plus builders for the GNSS and GNSS+attitude penalties.
 */
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace pcl_penalty_icp {

/** \brief Throws std::invalid_argument (message starts with `what`) unless `cov` is a
 * finite, symmetric (relative tolerance 1e-9) and positive-definite 3x3 matrix. */
void validateCovariance(const Eigen::Matrix3d& cov,
                        const std::string& what = "covariance");

/** \brief One penalty: e_k = q_k - T p_k (eq. 5) with covariance W_k.
 *
 * The information W_k^-1 is kept eigen-decomposed, W_k^-1 = sum_i n_i n_i^T / l_i, so
 * that e^T W_k^-1 e = sum_i (e^T n_i)^2 / l_i: three point-to-plane terms (eq. 3).
 */
class Penalty
{
public:
  /** \brief \param[in] point_map q_k, in the map (target) frame
   *  \param[in] point_scan p_k, in the scan (source) frame
   *  \param[in] covariance W_k (m^2), in the map frame
   *  \throws std::invalid_argument for a non-finite point or a covariance that is not
   *  finite, symmetric and positive-definite. */
  Penalty(const Eigen::Vector3d& point_map,
          const Eigen::Vector3d& point_scan,
          const Eigen::Matrix3d& covariance);

  const Eigen::Vector3d&
  pointMap() const
  {
    return point_map_;
  }
  const Eigen::Vector3d&
  pointScan() const
  {
    return point_scan_;
  }
  const Eigen::Matrix3d&
  covariance() const
  {
    return covariance_;
  }
  /** \brief Unit eigenvectors of W_k as columns, eigenvalues ascending. */
  const Eigen::Matrix3d&
  eigenvectors() const
  {
    return eigenvectors_;
  }
  const Eigen::Vector3d&
  eigenvalues() const
  {
    return eigenvalues_;
  }
  /** \brief e^T W_k^-1 e for e = q_k - T p_k. */
  double mahalanobisSquared(const Eigen::Isometry3d& T_map_scan) const;

private:
  Eigen::Vector3d point_map_;
  Eigen::Vector3d point_scan_;
  Eigen::Matrix3d covariance_;
  Eigen::Matrix3d eigenvectors_;
  Eigen::Vector3d eigenvalues_;
};

using Penalties = std::vector<Penalty>;

/** \brief GNSS penalty: q = antenna position in the map (ENU) frame, p = the antenna in
 * the scan frame (scan origin + lever arm), W = the receiver's position covariance. */
Penalty makeGnssPenalty(const Eigen::Vector3d& antenna_map,
                        const Eigen::Matrix3d& covariance,
                        const Eigen::Vector3d& lever_arm_scan
                        = Eigen::Vector3d::Zero());

/** \brief Geometry and uncertainty of the two attitude points. */
struct AttitudePenaltyConfig
{
  double gravity_arm = 10.0;        ///< m: the second point lies this far below (-z)
  double heading_arm = 10.0;        ///< m: the third point lies this far along heading
  double roll_pitch_stddev = 0.003; ///< rad, IMU roll/pitch (MTi-30: ~0.2 deg)
  double heading_stddev = 0.05;     ///< rad, heading after GNSS correction (~3 deg)
};

/** \brief The three-point GNSS + attitude penalty set of the paper.
 *
 * Point 1 is the GNSS penalty. In the map frame point 2 lies `gravity_arm` below it
 * along -z and point 3 `heading_arm` along the heading h (the horizontal projection of
 * the scan frame's x axis under R_map_scan, or of its y axis when x is near vertical).
 * In the scan frame the same offsets are placed with the IMU orientation:
 * p_2 = p_1 + R_map_scan^T (-a_g z), p_3 = p_1 + R_map_scan^T (a_h h). When T_map_scan
 * agrees with GNSS + IMU the three pairs coincide; otherwise they pull toward it.
 * Covariances: W_2 = W + diag((a_g s_rp)^2, (a_g s_rp)^2, 0);
 * W_3 = W + (a_h s_h)^2 l l^T + (a_h s_rp)^2 z z^T with l = z x h (the lateral axis).
 * W is added because the attitude points inherit the GNSS position error.
 *
 * \param[in] R_map_scan orientation of the scan frame in the map frame from the IMU
 *            (heading already corrected by GNSS). */
Penalties makeGnssAttitudePenalties(const Eigen::Vector3d& antenna_map,
                                    const Eigen::Matrix3d& covariance,
                                    const Eigen::Vector3d& lever_arm_scan,
                                    const Eigen::Quaterniond& R_map_scan,
                                    const AttitudePenaltyConfig& config
                                    = AttitudePenaltyConfig());

} // namespace pcl_penalty_icp
