/**
 * \file frame.h
 * \brief The frame record every dataset reader produces and the mapper consumes:
 *        one lidar scan with the GNSS fix and IMU orientation synchronised to it.
 *
 * Frames and conventions (shared by the simulator, the readers and the mapper):
 *  - map frame: local ENU (x east, y north, z up) in metres around a nearby origin;
 *  - scan frame: the lidar frame; T_map_scan maps scan points into the map frame;
 *  - IMU orientation: R_world_imu where world is ENU but its yaw comes from a
 *    magnetometer, so it carries an unknown heading offset (the mapper estimates it);
 *  - stamps in seconds (double), monotonically increasing within a dataset.
 */
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace pcl_penalty_icp {
namespace io {

/** \brief Quality of a GNSS solution (NavSatFix-like, with the RTK levels split). */
enum class GnssStatus : int {
  NoFix = -1,  ///< no position: the mapper adds no penalty
  Single = 0,  ///< autonomous / single point (metres)
  Float = 1,   ///< RTK float (decimetres)
  Fixed = 2    ///< RTK fixed (centimetres)
};

/** \brief One GNSS fix: antenna position in the map (ENU) frame and its reported
 * covariance. */
struct GnssFix
{
  double stamp = 0.0;                                       ///< s
  Eigen::Vector3d position_enu = Eigen::Vector3d::Zero();   ///< m, antenna, map frame
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity(); ///< m^2, ENU axes
  GnssStatus status = GnssStatus::Fixed;
  /// Geodetic position when the source had one (lat/lon in deg, alt in m).
  std::optional<Eigen::Vector3d> lat_lon_alt;
};

/** \brief One IMU attitude sample. */
struct ImuSample
{
  double stamp = 0.0;                                           ///< s
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity(); ///< R_world_imu
  Eigen::Vector3d rpy_stddev = Eigen::Vector3d::Constant(0.003);   ///< rad (roll, pitch, yaw)
};

/** \brief Fixed sensor geometry of a platform. */
struct Extrinsics
{
  /// Rotation+translation of the IMU in the lidar (scan) frame: p_scan = T_scan_imu p_imu.
  Eigen::Isometry3d T_scan_imu = Eigen::Isometry3d::Identity();
  /// GNSS antenna position in the scan frame (the lever arm), m.
  Eigen::Vector3d gnss_lever_arm_scan = Eigen::Vector3d::Zero();
};

/** \brief A scan with everything synchronised to its stamp. */
struct Frame
{
  std::size_t index = 0;
  double stamp = 0.0;  ///< s, the scan's reference time
  pcl::PointCloud<pcl::PointXYZI>::Ptr scan;  ///< points in the scan frame
  /// Per-point time offsets from `stamp` (s), empty when the source has none.
  std::vector<float> point_time;
  std::optional<GnssFix> gnss;  ///< fix nearest in time (within tolerance), or none
  std::optional<ImuSample> imu; ///< orientation interpolated at `stamp`, or none
};

} // namespace io
} // namespace pcl_penalty_icp
