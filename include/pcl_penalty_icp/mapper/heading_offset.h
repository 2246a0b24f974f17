/**
 * \file heading_offset.h
 * \brief The magnetometer heading offset from the GNSS track (Babin et al., FSR
 *        2019, section 3.3, step 1), for IMUs whose heading is magnetic.
 */
#pragma once

#include <pcl_penalty_icp/io/frame.h>
#include <pcl_penalty_icp/mapper/mapper_config.h>

#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief Yaw (rad, ENU, from east) of the IMU's x axis (the platform's forward
 * axis) under R_world_imu. */
double imuYaw(const Eigen::Quaterniond& R_world_imu);

/** \brief Wraps an angle to (-pi, pi]. */
double wrapAngle(double a);

/** \brief Magnetometer heading offset delta, R_world_imu = Rz(delta) R_map_imu, from
 * the GNSS track while the platform moves forward.
 *
 * Each observation is one stretch of track at least `heading_track_segment` long
 * (longer when the fix is worse: at least 20 horizontal sigmas) driven faster than
 * `moving_speed`: delta_obs = imu yaw - track heading. The first
 * `heading_estimation_distance` metres of such track give the initial estimate (a
 * length-weighted circular mean, with the variance 1 / sum(1 / r_i)); afterwards the
 * offset is a state of the prior, a random walk of heading_offset_walk rad per
 * sqrt(m) corrected by each observation with the Kalman gain P / (P + r) (H2), where
 * an observation's variance r is the track heading's ((sigma_1^2 + sigma_2^2) /
 * length^2) plus heading_observation_sigma^2 (H1). Standing
 * still, slow motion, a fix worse than 0.1 m (RTK float or worse) or a gap over 2 s
 * restarts the stretch and corrects nothing. After the initial estimate, observations
 * more than 60 deg off (reversing) are ignored. */
class HeadingOffsetEstimator
{
public:
  explicit HeadingOffsetEstimator(const PriorConfig& config);

  /** \brief Feeds one fix with the IMU orientation at its stamp. Returns true when
   * the fix completed an observation. Fixes must come in stamp order (older ones are
   * ignored). */
  bool add(const io::GnssFix& fix, const Eigen::Quaterniond& R_world_imu);

  bool
  known() const
  {
    return known_;
  }
  /** \brief delta (rad); 0 while unknown. */
  double
  offset() const
  {
    return offset_;
  }
  /** \brief Sets a known offset (e.g. estimated beforehand); later observations
   * still correct it unless `fixed` (a true-heading IMU: INS, OXTS), which makes
   * add() ignore every fix. */
  void setOffset(double delta, bool fixed = false);
  /** \brief m of forward track used so far. */
  double
  distanceUsed() const
  {
    return distance_used_;
  }
  /** \brief rad^2: the offset's variance (0 while unknown or when fixed). */
  double
  variance() const
  {
    return variance_;
  }
  std::size_t
  observations() const
  {
    return observations_;
  }

private:
  PriorConfig config_;
  bool known_ = false;
  bool fixed_ = false;
  double offset_ = 0.0;
  double variance_ = 0.0; ///< rad^2, of offset_ once known
  double sum_info_ = 0.0; ///< sum of 1 / r over the initial observations
  double sum_sin_ = 0.0, sum_cos_ = 0.0;
  double distance_used_ = 0.0;
  std::size_t observations_ = 0;
  std::optional<io::GnssFix> anchor_;
  double anchor_yaw_ = 0.0;
  double last_stamp_ = -1e300;
};

/** \brief Runs the estimator over whole streams (the IMU orientation interpolated at
 * each fix, fixes outside the IMU time span skipped). Returns the offset once
 * `heading_estimation_distance` of forward track was seen, nullopt otherwise. With
 * `keep_correcting` the offset returned is the one at the end of the streams. */
std::optional<double> estimateHeadingOffset(const std::vector<io::GnssFix>& gnss,
                                            const std::vector<io::ImuSample>& imu,
                                            const PriorConfig& config,
                                            bool keep_correcting = false);

} // namespace mapper
} // namespace pcl_penalty_icp
