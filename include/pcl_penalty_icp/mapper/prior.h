/**
 * \file prior.h
 * \brief The initial estimate of each scan (Babin et al., FSR 2019, section 3.3,
 *        step 1), from one filter: position, velocity and the map's offset with a
 *        covariance (PoseFilter), attitude from the IMU, one gate (MahalanobisGate)
 *        for fixes and registrations, and a mode table saying what each mode uses.
 */
#pragma once

#include <pcl_penalty_icp/io/frame.h>
#include <pcl_penalty_icp/mapper/accel_noise_estimator.h>
#include <pcl_penalty_icp/mapper/heading_offset.h>
#include <pcl_penalty_icp/mapper/mahalanobis_gate.h>
#include <pcl_penalty_icp/mapper/mapper_config.h>
#include <pcl_penalty_icp/mapper/mode_table.h>
#include <pcl_penalty_icp/mapper/pose_filter.h>

#include <Eigen/Geometry>

#include <optional>
#include <string>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief What the prior knows about one scan. */
struct PriorEstimate
{
  Eigen::Isometry3d T_map_scan = Eigen::Isometry3d::Identity();
  /// The scan origin predicted before this scan's fix (F1): where the map expects
  /// the scan (the map anchor compares the fix with it).
  Eigen::Vector3d predicted_position = Eigen::Vector3d::Zero();
  /// m^2: covariance of predicted_position (huge while the velocity is unknown: the
  /// map then does not know where to expect the scan).
  Eigen::Matrix3d predicted_position_covariance = Eigen::Matrix3d::Zero();
  /// m^2: covariance of the predicted scan origin (after this scan's fix, if any).
  Eigen::Matrix3d position_covariance = Eigen::Matrix3d::Zero();
  /// The prediction's velocity has been measured. Until then (the second scan) a
  /// fix's disagreement with the prediction is motion and map offset at once.
  bool velocity_known = false;
  /// rad: 1-sigma per axis of the predicted attitude.
  double rotation_sigma = 0.0;
  /// The fix to use as a penalty (usable, inside the gate or accepted on evidence).
  std::optional<io::GnssFix> gnss;
  /// Absolute IMU attitude of the scan frame in the map frame (heading corrected).
  std::optional<Eigen::Quaterniond> R_map_scan_imu;
  std::string translation_source; ///< "gnss" (the fix updated it), "filter", "none"
  std::string rotation_source; ///< "imu", "imu-increment", "constant-velocity", "none"
  bool gnss_rejected = false;  ///< a fix was there but failed the gate
  /// The fix failed the gate but the rejections before it agreed with it (the
  /// prediction, not the receiver, was off): accepted on evidence.
  bool gnss_reacquired = false;
  /// Mahalanobis distance^2 of the fix's innovation (-1: no fix).
  double gnss_mahalanobis_squared = -1.0;
};

/** \brief Predicts each scan's pose and keeps the filter of all modes.
 *
 * Per scan: the filter (PoseFilter) predicts position and velocity to the stamp
 * (F1, F2); the attitude is the IMU's (the IMU rotation change applied to the last
 * registered attitude in the registering modes, the absolute IMU attitude otherwise)
 * or, without an IMU, the last attitude turned at the last angular velocity. A usable
 * fix, its covariance scaled by gnss_covariance_scale, goes through the gate and, if
 * inside (or accepted on evidence), updates the filter (F3) and becomes the penalty.
 * After registration the mapper asks the same gate whether the registered pose fits
 * the prediction (acceptsRegistration) and gives it to update(), which updates the
 * filter with it (F4). Which measurements a mode uses is its row of kModeTable:
 * prior mode is this filter without registrations. Every fix of every grade is used
 * through its covariance; none is dropped for being imprecise. */
class Prior
{
public:
  /** \throws std::invalid_argument for an invalid gate setting. */
  Prior(const PriorConfig& config,
        const GateConfig& gate,
        const PenaltiesConfig& penalties,
        MapperMode mode,
        const io::Extrinsics& extrinsics);

  /** \brief Prediction for `frame` (also feeds the heading estimator). */
  PriorEstimate predict(const io::Frame& frame);

  /** \brief The registered pose T against the prediction, in the one gate: the scan
   * origin's innovation with S = filter covariance + C_position (F4), the
   * acceleration noise widened to the configured prior.accel_sigma (what the platform
   * can do, not what it did lately: F6 learns only from accepted registrations), and
   * the rotation's, log(R_T R_prior^T) in the map frame, with S = rotation_sigma^2 I +
   * C_rotation. Both must be inside; `why` gets the distances when they are not. */
  bool acceptsRegistration(const PriorEstimate& prior,
                           const Eigen::Isometry3d& T,
                           const Eigen::Matrix3d& C_rotation,
                           const Eigen::Matrix3d& C_position,
                           std::string* why = nullptr) const;

  /** \brief Learns the prediction's acceleration noise (AccelNoiseEstimator, F6) from
   * the registered pose T of the scan last predicted, which the gate accepted, with
   * its position covariance (registering modes, once the velocity is known; otherwise
   * nothing). */
  void learnMotionNoise(const Eigen::Isometry3d& T, const Eigen::Matrix3d& C_position);

  /** \brief m/s^2: the acceleration noise of the last prediction. */
  double
  accelSigma() const
  {
    return predicted_.accelSigma();
  }

  /** \brief The final pose of the scan last predicted. With `registration` (its
   * position covariance) the filter is updated with T (F4); without (prior mode, a
   * fallback), T is the prediction and the filter keeps its state. */
  void update(const io::Frame& frame,
              const PriorEstimate& prior,
              const Eigen::Isometry3d& T,
              const std::optional<Eigen::Matrix3d>& registration = std::nullopt);

  /** \brief The fix of `prior` was moved (shiftFixes: the map frame moved): redoes
   * predict()'s tentative update with it and sets prior.T_map_scan's position. */
  void reapplyFix(PriorEstimate& prior);

  /** \brief The map frame moved by `delta` in ENU (the map's offset grew by delta):
   * the fixes, given in the map frame, move by -delta. */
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
  const PoseFilter&
  filter() const
  {
    return filter_;
  }
  /** \brief The filter after this scan's prediction, before its measurements. */
  const PoseFilter&
  predictedFilter() const
  {
    return predicted_;
  }

  /** \brief rad: how far the map's heading may be from the GNSS frame's (the heading
   * offset's sigma: 0 for a true heading, 0.5 while a magnetic one is unknown). */
  double headingSigma() const;

private:
  Eigen::Quaterniond mapScanFromImu(const Eigen::Quaterniond& R_world_imu) const;

  PriorConfig config_;
  PenaltiesConfig penalties_;
  ModeRow row_;
  io::Extrinsics extrinsics_;
  Eigen::Quaterniond R_imu_scan_;
  HeadingOffsetEstimator heading_;
  PoseFilter filter_;
  PoseFilter predicted_; ///< filter_ before this scan's fix (registering modes)
  MahalanobisGate gate_;
  AccelNoiseEstimator accel_;
  double predict_dt_ = 0.0; ///< s: the time of the last prediction
  std::size_t frames_ = 0;
  double last_stamp_ = 0.0;
  Eigen::Isometry3d last_pose_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d last_delta_ = Eigen::Isometry3d::Identity(); ///< T_{k-2}^-1 T_{k-1}
  double last_dt_ = 0.0;
  std::optional<Eigen::Quaterniond> last_imu_;
};

} // namespace mapper
} // namespace pcl_penalty_icp
