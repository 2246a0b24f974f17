/**
 * \file platform.h
 * \brief Sensor mounting on the sleigh (towed by a snowmobile or pulled by hand).
 *
 * Body frame: x forward, y left, z up, origin on the sleigh deck centre.
 * Lidar (scan) frame: rotation axis z tilted `lidar_tilt_deg` forward from the body's
 * vertical (R_body_lidar = Ry(tilt)), so azimuth 0 looks ahead and down at the snow.
 * IMU frame: aligned with the body (level mount on the deck), so
 * T_scan_imu = T_body_lidar^-1 T_body_imu has rotation Ry(-tilt).
 * GNSS: antenna phase centre on a mast, given in the body frame.
 */
#pragma once

#include <Eigen/Geometry>

namespace pcl_penalty_icp {
namespace sim {

struct PlatformConfig
{
  Eigen::Vector3d lidar_position_body{0.45, 0.0, 1.05};
  double lidar_tilt_deg = 27.0; ///< rotation axis, forward from vertical
  Eigen::Vector3d imu_position_body{0.30, 0.0, 0.85};
  Eigen::Vector3d gnss_antenna_body{-0.10, 0.0, 1.75};

  /** \brief Throws std::invalid_argument on a bad value. */
  void validate() const;

  Eigen::Isometry3d T_body_lidar() const;
  Eigen::Isometry3d T_body_imu() const;
  /** \brief p_scan = T_scan_imu p_imu (io::Extrinsics::T_scan_imu). */
  Eigen::Isometry3d
  T_scan_imu() const
  {
    return T_body_lidar().inverse() * T_body_imu();
  }
  /** \brief GNSS antenna in the scan frame (io::Extrinsics::gnss_lever_arm_scan). */
  Eigen::Vector3d
  gnssLeverArmScan() const
  {
    return T_body_lidar().inverse() * gnss_antenna_body;
  }
};

} // namespace sim
} // namespace pcl_penalty_icp
