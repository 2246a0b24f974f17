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
 *
 * A direction penalty (Penalty::direction) pairs two vectors instead of two points:
 * e_k = d_map - R d_scan, which translation does not change. It is the difference of
 * two point penalties that share one error (the attitude points of the paper share
 * the GNSS position's): for e_1 with covariance W and e_2 = e_1 + a with a independent
 * of covariance A, the joint cost is e_1^T W^-1 e_1 + (e_2 - e_1)^T A^-1 (e_2 - e_1).
 */
class Penalty
{
public:
  enum class Kind {
    Point,    ///< e = q - T p
    Direction ///< e = d_map - R d_scan (translation-free)
  };

  /** \brief \param[in] point_map q_k, in the map (target) frame
   *  \param[in] point_scan p_k, in the scan (source) frame
   *  \param[in] covariance W_k (m^2), in the map frame
   *  \throws std::invalid_argument for a non-finite point or a covariance that is not
   *  finite, symmetric and positive-definite. */
  Penalty(const Eigen::Vector3d& point_map,
          const Eigen::Vector3d& point_scan,
          const Eigen::Matrix3d& covariance);

  /** \brief A direction penalty: d_map (map frame) against R d_scan, covariance W_k.
   * \throws std::invalid_argument as the constructor. */
  static Penalty direction(const Eigen::Vector3d& direction_map,
                           const Eigen::Vector3d& direction_scan,
                           const Eigen::Matrix3d& covariance);

  Kind
  kind() const
  {
    return kind_;
  }
  bool
  isDirection() const
  {
    return kind_ == Kind::Direction;
  }
  /** \brief q_k (a direction penalty: d_map). */
  const Eigen::Vector3d&
  pointMap() const
  {
    return point_map_;
  }
  /** \brief p_k (a direction penalty: d_scan). */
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
  /** \brief e^T W_k^-1 e for e = q_k - T p_k (a direction penalty: d_map - R d_scan).
   */
  double mahalanobisSquared(const Eigen::Isometry3d& T_map_scan) const;

private:
  Kind kind_ = Kind::Point;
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
  /// true: points 2 and 3 enter as direction penalties relative to point 1 (their
  /// error shared with the GNSS fix modelled, see below); false: the paper's three
  /// independent point penalties.
  bool correlated = true;
};

/** \brief The three-point GNSS + attitude penalty set of the paper.
 *
 * Point 1 is the GNSS penalty. In the map frame point 2 lies `gravity_arm` below it
 * along -z and point 3 `heading_arm` along the heading h (the horizontal projection of
 * the scan frame's x axis under R_map_scan, or of its y axis when x is near vertical).
 * In the scan frame the same offsets are placed with the IMU orientation:
 * p_2 = p_1 + R_map_scan^T (-a_g z), p_3 = p_1 + R_map_scan^T (a_h h). When T_map_scan
 * agrees with GNSS + IMU the three pairs coincide; otherwise they pull toward it.
 * Attitude covariances: A_2 = (a_g s_rp)^2 I;
 * A_3 = (a_h s_h)^2 l l^T + (a_h s_rp)^2 (z z^T + h h^T) with l = z x h (the lateral
 * axis); the component along each arm is not observed by a rotation and only keeps A
 * positive-definite.
 *
 * Points 2 and 3 inherit the GNSS position error. With `config.correlated` (default)
 * that is modelled exactly: they are returned as direction penalties
 * (q_2 - q_1) vs (p_2 - p_1) with covariance A (see Penalty), so the attitude
 * constrains rotation only, as tightly as the IMU allows, whatever the GNSS sigma, and
 * the GNSS position is counted once. Without it (the paper's construction) they are
 * point penalties with covariance W + A: under a poor fix (W of metres) they constrain
 * almost nothing, and the fix's position enters three times.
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
