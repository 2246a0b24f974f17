/**
 * \file map_alignment.h
 * \brief Where the whole map frame lies in ENU: one rigid motion (a turn about the
 *        vertical and a translation) fitted to every accepted fix (equations A1-A3).
 */
#pragma once

#include <Eigen/Geometry>

#include <limits>
#include <vector>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief One accepted fix and the registered antenna at its scan. */
struct AlignmentPair
{
  Eigen::Vector3d antenna = Eigen::Vector3d::Zero(); ///< registered, map frame (m)
  Eigen::Vector3d fix = Eigen::Vector3d::Zero();     ///< ENU (m)
  /// m^2: the fix's covariance plus the registered antenna's.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
};

/** \brief The result of fitMapAlignment(). */
struct MapAlignmentFit
{
  /// ENU from map frame: p_enu = T_enu_map p_map. Identity when nothing was fitted.
  Eigen::Isometry3d T_enu_map = Eigen::Isometry3d::Identity();
  double yaw = 0.0;       ///< rad, the turn about the vertical
  double yaw_sigma = 0.0; ///< rad, its 1-sigma from the fit (A3)
  std::size_t pairs = 0;  ///< pairs with a positive-definite covariance
};

/** \brief The map frame's rigid motion into ENU that best explains the fixes.
 *
 * The map is built by the registrations, so its shape is ICP's; where it lies in ENU
 * is one unknown rigid motion: the translation of the map anchor and a turn about the
 * vertical (an IMU's heading offset, magnetic or from a first attitude, turns the
 * whole map; roll and pitch are gravity's and stay). With a_i the registered antenna
 * (map frame), f_i the fix and C_i their covariance:
 *
 * (A1) min over yaw, t: sum_i r_i^T C_i^-1 r_i + yaw^2 / sigma_yaw^2,
 *      r_i = Rz(yaw) a_i + t - f_i;
 * (A2) solved by Gauss-Newton on (yaw, t) from the weighted 2-D Procrustes turn (the
 *      scalar weights 1 / trace(C_i)), about the pairs' weighted centroid;
 * (A3) yaw's variance: the (0, 0) entry of the inverse normal matrix. It takes the
 *      fixes' errors as independent: where a receiver's errors are correlated over
 *      many fixes (tens of seconds for single and float solutions) it is optimistic.
 *
 * sigma_yaw is what the heading of the map frame is known to before any fix (the
 * IMU's yaw sigma at the first scan and the heading offset's); <= 0 keeps yaw = 0 (a
 * translation only), +inf leaves it to the fixes. A turn the fixes do not observe
 * (a single place) stays at the prior's 0. Pairs whose covariance is not finite and
 * positive-definite are skipped; none left: identity. A finite `start_yaw` (e.g. the
 * last fit's, for pairs that only grew) replaces the Procrustes start. */
MapAlignmentFit fitMapAlignment(const std::vector<AlignmentPair>& pairs,
                                double yaw_sigma,
                                double start_yaw
                                = std::numeric_limits<double>::quiet_NaN());

} // namespace mapper
} // namespace pcl_penalty_icp
