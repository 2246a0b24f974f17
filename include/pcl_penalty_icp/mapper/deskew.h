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
 *
 * A constant rate misses what shakes the sensor inside a sweep: vibration of a few Hz
 * (a towed sleigh, a rough trail) turns it by up to a degree in 0.1 s. With an IMU of
 * enough rate the rotation is taken from its samples instead: a cubic p(t) is fitted
 * by least squares to their rotation vectors Log(R_ref^T R_world_imu(t_i)) over the
 * sweep (averaging their white noise), and
 *
 *     R_stamp_t = R_si Exp(p(0))^T Exp(p(t)) R_si^T,   R_si = R_scan_imu,         (D4)
 *
 * replaces Exp(w t) in D1; the translation stays V(w t) v t.
 */
#pragma once

#include <pcl_penalty_icp/parallelism.h>

#include <pcl_penalty_icp/io/frame.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief D4's fit of the IMU rotation inside a sweep: p(t) = C [1, s, s^2, s^3]^T
 * with s = (t - t_mid) / half_span, t in s from the frame stamp. */
struct ImuRotationFit
{
  Eigen::Matrix<double, 3, 4> coeffs = Eigen::Matrix<double, 3, 4>::Zero();
  double t_mid = 0.0, half_span = 1.0; ///< s; the fit holds on t_mid +- half_span
  Eigen::Matrix3d R0_inv = Eigen::Matrix3d::Identity();     ///< Exp(p(0))^T
  Eigen::Matrix3d R_scan_imu = Eigen::Matrix3d::Identity(); ///< R_si

  /** \brief R_stamp_t of D4 in the scan frame, t clamped to the fitted span. */
  Eigen::Matrix3d rotation(double t) const;
  /** \brief dp/dt at t turned into the scan frame (rad/s): the body rate there. */
  Eigen::Vector3d rate(double t) const;
};

/** \brief The constant twist of D1 (with D4's rotation when there is one) and where
 * it came from. */
struct SweepMotion
{
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero(); ///< rad/s, scan frame
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();  ///< m/s, scan frame
  std::string rotation_source;    ///< "imu" (D4), "imu-rate", "constant-velocity", ""
  std::string translation_source; ///< "constant-velocity" or "" (none)
  /// D4: the rotation from the IMU samples, replacing Exp(w t) where it holds (beyond
  /// its span the rate w continues it).
  std::optional<ImuRotationFit> imu_rotation;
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

/** \brief D4's cubic through the IMU samples with stamps in [stamp + t0, stamp + t1];
 * none with fewer than 8 samples or when they span less than half of [t0, t1] (an
 * IMU too slow to see vibration: imuAngularVelocity's rate is then the better
 * estimate). */
std::optional<ImuRotationFit> imuRotationFit(const std::vector<io::ImuSample>& samples,
                                             double stamp,
                                             double t0,
                                             double t1,
                                             const Eigen::Matrix3d& R_scan_imu);

/** \brief Per-point times of D3 (s from the stamp), one per point of `scan`
 * (non-finite points get 0). Empty when `timing.stamp` is None. In parallel from
 * parallelism.min_points_for_threads_search points on (the same times). */
std::vector<float> azimuthPointTimes(const pcl::PointCloud<pcl::PointXYZI>& scan,
                                     const io::SweepTiming& timing,
                                     const Parallelism& parallelism = Parallelism());

/** \brief The times to deskew `frame` with: its time field when it has one per point
 * ("point-time"), else D3 from its sweep timing ("azimuth"), else none (""). A time
 * field whose values are not finite or reach beyond 1 s from the stamp (absolute
 * stamps, or a unit mistake) is not a sweep's: none, with `source` saying why. */
std::vector<float> framePointTimes(const io::Frame& frame,
                                   std::string& source,
                                   const Parallelism& parallelism = Parallelism());

/** \brief D2 applied to every point of `scan` in place (intensity kept), D1 evaluated
 * at the edges of time bins of at most 20 us and interpolated linearly in between
 * (within 1e-5 m of the exact D2 at 80 m turning at 1 rad/s; a dense sweep has a time
 * per point). `times` must hold one time per point; throws std::invalid_argument
 * otherwise; a time that is not finite gives a non-finite point. In parallel from
 * parallelism.min_points_for_threads_search points on (the same points for any
 * thread count). */
void deskewScan(pcl::PointCloud<pcl::PointXYZI>& scan,
                const std::vector<float>& times,
                const SweepMotion& motion,
                const Parallelism& parallelism = Parallelism());

} // namespace mapper
} // namespace pcl_penalty_icp
