/**
 * \file trajectory_streams.h
 * \brief GNSS and IMU streams generated from a ground-truth trajectory (real scans in
 *        the loop): the simulator's GnssModel in its fixed-grade mode and its ImuModel
 *        as an INS (true heading) or an AHRS (magnetic, with a heading offset).
 *
 * Given T_map_scan(t) (the ground truth, map frame z up), the antenna is at
 * T_map_scan(t) * gnss_lever_arm_scan and the IMU attitude is
 * R_map_imu(t) = R_map_scan(t) R_scan_imu, the frames of io/frame.h. The receiver's
 * error is a first-order Gauss-Markov process per axis with the grade's sigma and
 * correlation time (vertical sigma twice the horizontal for the named grades, the
 * usual VDOP / HDOP ratio).
 *
 * A ground truth from a 2D localization (nuScenes: x, y and yaw, z set to 0) has no
 * height to give: with `ground_truth_height = false` the fixes report none either
 * (their covariance widened by kNoHeightSigma along the normal of the plane the
 * ground truth lies in, io::fitTrajectoryPlane), so that no mapper takes that plane's
 * height for a measurement of the road's.
 *
 * \code
 * pcl_penalty_icp::sim::StreamsConfig c;
 * c.gnss.grade = pcl_penalty_icp::sim::receiverGrade("float");
 * const auto s = pcl_penalty_icp::sim::simulateStreams(truth, t0, t1, c);
 * \endcode
 */
#pragma once

#include <pcl_penalty_icp/io/frame.h>
#include <pcl_penalty_icp/io/trajectory_io.h>
#include <pcl_penalty_icp/sim/gnss_model.h>
#include <pcl_penalty_icp/sim/imu_model.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pcl_penalty_icp {
namespace sim {

/** \brief The named receiver grades:
 *  - `rtk`: Fixed, 0.02 m horizontal, 0.04 m vertical, tau 30 s;
 *  - `float`: Float, 0.4 m / 0.8 m, tau 30 s;
 *  - `single`: Single, 1.5 m / 3.0 m, tau 40 s.
 * Throws std::invalid_argument naming `name` and the known grades otherwise. */
GnssGrade receiverGrade(const std::string& name);

/** \brief Sigma (m) a fix reports along the normal of a ground truth without height:
 * no information (a scan sees tens of metres, a drive climbs a few). */
constexpr double kNoHeightSigma = 100.0;

/** \brief Everything the generator needs besides the trajectory. */
struct StreamsConfig
{
  /// Receiver (its `grade` must be set); no outliers or dropouts unless asked for.
  GnssConfig gnss = defaultGnss();
  ImuConfig imu = ImuConfig::ins(); ///< INS by default; an AHRS: ImuConfig{}
  io::Extrinsics extrinsics;        ///< T_scan_imu and the antenna lever arm
  std::uint64_t seed = 1;
  /// False for a ground truth whose height is not measured (2D + yaw localization):
  /// the fixes then give no height (kNoHeightSigma along its plane's normal).
  bool ground_truth_height = true;

  /** \brief The GnssConfig with rtk's grade, 5 Hz, outliers and dropouts off. */
  static GnssConfig defaultGnss();
  /** \brief Throws std::invalid_argument naming the bad field. */
  void validate() const;
};

/** \brief The generated streams, with the truth behind each GNSS epoch. */
struct TrajectoryStreams
{
  std::vector<GnssSample> gnss;
  std::vector<io::ImuSample> imu;
};

/** \brief T_map_scan at `stamp`: linear in translation, slerp in rotation between the
 * two bracketing poses (exact at a pose's stamp). `trajectory` sorted by stamp. Throws
 * std::out_of_range when `stamp` lies outside it (by more than 1e-9 s). */
Eigen::Isometry3d interpolatePose(const std::vector<io::StampedPose>& trajectory,
                                  double stamp);

/** \brief GNSS epochs from t0 to t1 at config.gnss.rate_hz and IMU samples at
 * config.imu.rate_hz (at `scan_stamps` when 0), from the ground truth
 * `T_map_scan`. Throws std::out_of_range when the trajectory does not cover [t0, t1],
 * std::invalid_argument for a bad config. Same inputs and seed, same streams. */
TrajectoryStreams simulateStreams(const std::vector<io::StampedPose>& T_map_scan,
                                  double t0,
                                  double t1,
                                  const StreamsConfig& config,
                                  const std::vector<double>& scan_stamps = {});

} // namespace sim
} // namespace pcl_penalty_icp
