/**
 * \file deskew.h
 * \brief Motion compensation of a spinning-lidar sweep: every point is moved from the
 *        scan frame at its own firing time into the scan frame at the frame stamp.
 *
 * A spinning lidar fires its points over one revolution (0.1 s at 10 Hz) while the
 * platform moves; each point is reported in the sensor frame of its own time t (s
 * from the stamp). With the sensor's motion inside the sweep taken as a constant
 * twist xi = (w, v) (angular and linear velocity in the sensor frame), the pose at t
 * in the frame at the stamp is the SE(3) exponential
 *
 *     T_stamp_t = Exp(t xi) = [ Exp(phi) | V(phi) v t ],   phi = w t,          (D1)
 *     V(phi) = I + (1 - cos a) / a^2 [phi]x + (a - sin a) / a^3 [phi]x^2,  a = |phi|
 *
 * (exact for a constant twist: a car on an arc) and the point in the frame at the
 * stamp is
 *
 *     p_stamp = T_stamp_t p_t.                                               (D2)
 *
 * Point times come from the scan's time field, or, without one,
 * from its azimuth and the reader's SweepTiming:
 *
 *     f = wrap_[0, 2pi)( s (atan2(y, x) - a0) ) / 2pi,   t = (f - r) T         (D3)
 *
 * with s = +1 counter-clockwise, -1 clockwise, a0 the start azimuth, T the period and
 * r = 0, 1/2, 1 for a stamp at the start, middle or end of the sweep.
 */
#pragma once

#include <pcl_penalty_icp/io/frame.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief The constant twist of D1 and where it came from. */
struct SweepMotion
{
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero(); ///< rad/s, scan frame
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();  ///< m/s, scan frame
  std::string rotation_source;    ///< "imu", "constant-velocity" or "" (none)
  std::string translation_source; ///< "constant-velocity" or "" (none)
};

/** \brief T_stamp_t of D1. */
Eigen::Isometry3d sweepPose(const SweepMotion& motion, double t);

/** \brief The twist of a constant-velocity motion `delta` = T_{k-1}^-1 T_k over `dt`
 * seconds (the last registrations), D1 inverted: w = Log(R_delta) / dt,
 * v = V(Log(R_delta))^-1 t_delta / dt. A non-positive or non-finite dt gives no
 * motion (empty sources). */
SweepMotion constantVelocityMotion(const Eigen::Isometry3d& delta, double dt);

/** \brief The angular velocity in the scan frame from IMU orientations: the
 * least-squares slope of the rotation vectors Log(R_ref^T R_world_imu(t_i)) over the
 * samples with t_i in [t0, t1] (R_ref the sample nearest the middle), turned into the
 * scan frame by R_scan_imu = T_scan_imu.linear(). The slope averages the samples'
 * white noise (sigma sqrt(12 / (N W^2)) over N samples spanning W seconds), which an
 * increment between two samples would not. None with fewer than 3 samples or when
 * they span less than half of [t0, t1]. */
std::optional<Eigen::Vector3d>
imuAngularVelocity(const std::vector<io::ImuSample>& samples,
                   double t0,
                   double t1,
                   const Eigen::Matrix3d& R_scan_imu);

/** \brief Per-point times of D3 (s from the stamp), one per point of `scan`
 * (non-finite points get 0). Empty when `timing.stamp` is None. */
std::vector<float> azimuthPointTimes(const pcl::PointCloud<pcl::PointXYZI>& scan,
                                     const io::SweepTiming& timing);

/** \brief The times to deskew `frame` with: its time field when it has one per point
 * ("point-time"), else D3 from its sweep timing ("azimuth"), else none (""). A time
 * field whose values are not finite or reach beyond 1 s from the stamp (absolute
 * stamps, or a unit mistake) is not a sweep's: none, with `source` saying why. */
std::vector<float> framePointTimes(const io::Frame& frame, std::string& source);

/** \brief D2 applied to every point of `scan` in place (intensity kept). `times` must
 * hold one time per point; throws std::invalid_argument otherwise. */
void deskewScan(pcl::PointCloud<pcl::PointXYZI>& scan,
                const std::vector<float>& times,
                const SweepMotion& motion);

} // namespace mapper
} // namespace pcl_penalty_icp
