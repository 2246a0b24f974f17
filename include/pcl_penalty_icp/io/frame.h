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
  NoFix = -1, ///< no position: the mapper adds no penalty
  Single = 0, ///< autonomous / single point (metres)
  Float = 1,  ///< RTK float (decimetres)
  Fixed = 2   ///< RTK fixed (centimetres)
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
  double stamp = 0.0;                                              ///< s
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity(); ///< R_world_imu
  Eigen::Vector3d rpy_stddev
      = Eigen::Vector3d::Constant(0.003); ///< rad (roll, pitch, yaw)
};

/** \brief Fixed sensor geometry of a platform. */
struct Extrinsics
{
  /// Rotation+translation of the IMU in the lidar (scan) frame: p_scan = T_scan_imu
  /// p_imu.
  Eigen::Isometry3d T_scan_imu = Eigen::Isometry3d::Identity();
  /// GNSS antenna position in the scan frame (the lever arm), m.
  Eigen::Vector3d gnss_lever_arm_scan = Eigen::Vector3d::Zero();
};

/** \brief How the points of a sweep were timed, for a scan without a per-point time
 * field: the time of a point follows from its azimuth. Each reader declares its own
 * (DatasetInfo::sweep); the default, `Stamp::None`, says the timing is not known and
 * such a scan is taken as it is (no motion compensation without point times).
 *
 * A spinning lidar turns once per `period`; the sweep starts at azimuth
 * `start_azimuth` (atan2(y, x) in the scan frame) and turns clockwise or
 * counter-clockwise seen from +z; the frame stamp lies at the start, the middle or the
 * end of the sweep. Declared values:
 *  - KITTI raw / KITTI-360 velodyne (HDL-64E, 10 Hz): stamp at the middle (the
 *    cameras are triggered when the lidar faces forward, azimuth 0, per the KITTI raw
 *    devkit readme), counter-clockwise, starting behind (pi): the .bin files store
 *    each ring from -180 to +180 deg;
 *  - the simulator (src/sim/lidar.cpp): stamp at the start, clockwise from azimuth 0,
 *    one revolution per 1/rate_hz (its distorted scans carry per-point times anyway);
 *  - nuScenes LIDAR_TOP (HDL-32E, 20 Hz): stamp at the end of the rotation (nuScenes
 *    "data collection" notes), clockwise. */
struct SweepTiming
{
  enum class Stamp {
    None,   ///< timing unknown (or the scan is not distorted): no azimuth times
    Start,  ///< the stamp is when the sweep starts
    Middle, ///< ... when it is half done
    End     ///< ... when it ends
  };
  Stamp stamp = Stamp::None;
  bool clockwise = false; ///< spin seen from +z of the scan frame
  double period = 0.1;    ///< s, one revolution
  double start_azimuth = 3.14159265358979323846; ///< rad, where the sweep starts

  /** \brief The KITTI raw / KITTI-360 velodyne timing (see above). */
  static SweepTiming
  kitti()
  {
    SweepTiming t;
    t.stamp = Stamp::Middle;
    return t;
  }
};

/** \brief "none", "start", "middle", "end" (case-sensitive); throws
 * std::invalid_argument naming the accepted names otherwise. */
SweepTiming::Stamp parseSweepStamp(const std::string& name);
std::string toString(SweepTiming::Stamp stamp);

/** \brief A scan with everything synchronised to its stamp. */
struct Frame
{
  std::size_t index = 0;
  double stamp = 0.0;                        ///< s, the scan's reference time
  pcl::PointCloud<pcl::PointXYZI>::Ptr scan; ///< points in the scan frame
  /// Per-point time offsets from `stamp` (s), empty when the source has none.
  std::vector<float> point_time;
  std::optional<GnssFix> gnss;  ///< fix nearest in time (within tolerance), or none
  std::optional<ImuSample> imu; ///< orientation interpolated at `stamp`, or none
  /// The raw IMU samples within kImuWindow of `stamp` (the rotation inside the
  /// sweep, for motion compensation), in stamp order.
  std::vector<ImuSample> imu_window;
  SweepTiming sweep; ///< the reader's declaration (DatasetInfo::sweep)

  static constexpr double kImuWindow = 0.3; ///< s either side of the stamp
};

} // namespace io
} // namespace pcl_penalty_icp
