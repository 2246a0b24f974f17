/**
 * \file prior.h
 * \brief The initial estimate of each scan (Babin et al., FSR 2019, section 3.3,
 *        step 1): the magnetometer heading offset from the GNSS track, and the
 *        prior pose from the GNSS translation increment and the IMU rotation change.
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
 * length-weighted circular mean); afterwards each observation corrects the offset by
 * `heading_correction_gain` (the IMU heading stays corrected while moving). Standing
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

/** \brief What the prior knows about one scan. */
struct PriorEstimate
{
  Eigen::Isometry3d T_map_scan = Eigen::Isometry3d::Identity();
  /// The fix to use as a penalty (valid status, passed the gate), if any.
  std::optional<io::GnssFix> gnss;
  /// Absolute IMU attitude of the scan frame in the map frame (heading corrected).
  std::optional<Eigen::Quaterniond> R_map_scan_imu;
  std::string
      translation_source; ///< "gnss", "gnss-increment", "constant-velocity", "none"
  std::string rotation_source; ///< "imu", "imu-increment", "constant-velocity", "none"
  bool gnss_rejected = false;  ///< a fix was there but failed the gate
  /// The fix failed the gate but was accepted after gate.max_rejections in a row.
  bool gnss_reacquired = false;
  /// The fix's translation increment disagreed with the constant-velocity motion
  /// (beyond gate.sigmas): the prior kept constant velocity.
  bool gnss_increment_rejected = false;
};

/** \brief Predicts each scan's pose from the previous estimate, GNSS and IMU.
 *
 * In `Prior` mode the pose is absolute: position from the fix (antenna minus the
 * lever arm), attitude from the IMU with the corrected heading. In the ICP modes it
 * is the last estimate moved by the GNSS translation increment (both fixes good:
 * sigma_h <= prior.gnss_max_sigma, at most 1 s apart) and turned by the IMU rotation
 * change; without them, constant velocity. An increment that disagrees with the
 * constant-velocity motion beyond gate.sigmas (covariances: the two fixes',
 * decorrelated over PriorConfig::gnss_error_correlation_s, and an unpredicted
 * acceleration PriorConfig::accel_sigma) is a jump the platform cannot have
 * made: a multipath outlier the receiver's covariance does not cover, or a float fix
 * turning RTK. It is not handed to ICP as a start metres off; constant velocity is
 * used instead, and the fix does not become the next increment's anchor.
 *
 * The gate (GateConfig::sigmas) compares a fix with the predicted antenna
 * position; in Baseline mode, whose map is not tied to ENU, with the last accepted fix
 * moved by the predicted motion since then. */
class Prior
{
public:
  /** \brief `penalties` for PenaltiesConfig::gnss_covariance_scale, which scales the
   * fixes' covariances before the gate (and in PriorEstimate::gnss). */
  Prior(const PriorConfig& config,
        const GateConfig& gate,
        const PenaltiesConfig& penalties,
        MapperMode mode,
        const io::Extrinsics& extrinsics);

  /** \brief Prediction for `frame` (also feeds the heading estimator). */
  PriorEstimate predict(const io::Frame& frame);

  /** \brief The final pose of the scan last predicted. */
  void update(const io::Frame& frame,
              const PriorEstimate& prior,
              const Eigen::Isometry3d& T);

  /** \brief The fixes given so far were in a map frame that has since moved by
   * `delta` in ENU (the map's offset grew by delta): the fix kept as the anchor of the
   * GNSS increment moves by -delta with them. */
  void shiftFixes(const Eigen::Vector3d& delta);

  /** \brief The motion between the last two poses given to update(), T_{k-2}^-1
   * T_{k-1}, and the time between them (the constant velocity of the last
   * registrations); false before two frames. */
  bool
  lastMotion(Eigen::Isometry3d& delta, double& dt) const
  {
    if (frames_ < 2 || !(last_dt_ > 0.0))
      return false;
    delta = last_delta_;
    dt = last_dt_;
    return true;
  }

  HeadingOffsetEstimator&
  heading()
  {
    return heading_;
  }
  const HeadingOffsetEstimator&
  heading() const
  {
    return heading_;
  }

private:
  Eigen::Quaterniond mapScanFromImu(const Eigen::Quaterniond& R_world_imu) const;
  bool goodForIncrement(const io::GnssFix& fix) const;
  bool incrementAgreesWithMotion(const Eigen::Vector3d& t_cv,
                                 const Eigen::Vector3d& t_gnss,
                                 const Eigen::Matrix3d& C_increment,
                                 double dt) const;

  PriorConfig config_;
  GateConfig gate_;
  double gnss_covariance_scale_;
  MapperMode mode_;
  io::Extrinsics extrinsics_;
  Eigen::Quaterniond R_imu_scan_;
  HeadingOffsetEstimator heading_;
  std::size_t frames_ = 0;
  double last_stamp_ = 0.0;
  Eigen::Isometry3d last_pose_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d last_delta_ = Eigen::Isometry3d::Identity(); ///< T_{k-2}^-1 T_{k-1}
  double last_dt_ = 0.0;
  std::optional<Eigen::Quaterniond> last_imu_;
  // Anchor of the GNSS increment: the last good fix and the pose estimated then.
  std::optional<io::GnssFix> anchor_fix_;
  Eigen::Isometry3d anchor_pose_ = Eigen::Isometry3d::Identity();
  double last_accepted_fix_stamp_ = -1e300;
  // The last accepted fix and the pose estimated then (the baseline's gate).
  std::optional<io::GnssFix> last_fix_;
  Eigen::Isometry3d last_fix_pose_ = Eigen::Isometry3d::Identity();
  double last_accepted_sigma_ = 0.0; ///< m, sqrt(trace) of the last accepted fix
  int rejected_in_row_
      = 0; ///< usable fixes that failed the gate since the last accepted
};

} // namespace mapper
} // namespace pcl_penalty_icp
