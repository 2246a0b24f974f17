/**
 * \file imu_model.h
 * \brief AHRS attitude model (Xsens MTi-30-like): unbiased roll/pitch with white
 *        noise; yaw from a magnetometer with a constant offset plus slow wander.
 *
 * With R_map_imu = Rz(yaw) Ry(pitch) Rx(roll) the true attitude, the reported one is
 * R_world_imu = Rz(yaw + offset + wander(t) + n_y) Ry(pitch + n_p) Rx(roll + n_r),
 * i.e. R_world_imu ~ Rz(offset) R_map_imu: the "world" frame of the IMU is the map
 * frame turned by the magnetometer offset about the vertical.
 *
 * The same model is an INS (true heading) with `heading = io::HeadingReference::True`
 * (ImuConfig::ins()): no offset, the yaw error is the slow wander plus white noise.
 */
#pragma once

#include <pcl_penalty_icp/io/frame.h>
#include <pcl_penalty_icp/io/heading_reference.h>

#include <cstdint>
#include <functional>
#include <vector>

namespace pcl_penalty_icp {
namespace sim {

struct ImuConfig
{
  double rate_hz = 100.0;              ///< 0: one sample per scan stamp
  double roll_pitch_sigma_deg = 0.15;  ///< white noise, unbiased
  double yaw_sigma_deg = 0.3;          ///< white noise on top of the wander
  double yaw_offset_deg = 17.0;        ///< constant magnetometer heading offset
  double yaw_wander_deg = 1.5;         ///< peak slow wander around the offset
  double yaw_wander_period_s = 240.0;  ///< typical wander period
  double reported_yaw_sigma_deg = 2.0; ///< sd_yaw written in the records
  /// Magnetic: an AHRS (the defaults above). True: an INS, yaw_offset_deg must be 0.
  io::HeadingReference heading = io::HeadingReference::Magnetic;

  /** \brief An INS of the OXTS RT3003 class (true heading): roll/pitch 0.03 deg,
   * heading 0.1 deg, a 0.1 deg wander, no offset. */
  static ImuConfig ins();

  void validate() const;
};

class ImuModel
{
public:
  ImuModel(const ImuConfig& config, std::uint64_t seed);

  /** \brief offset + wander at `stamp` (rad), without the white noise. */
  double yawErrorAt(double stamp) const;

  /** \brief One sample per stamp; `R_map_imu(t)` is the true IMU attitude. */
  std::vector<io::ImuSample>
  simulate(const std::vector<double>& stamps,
           const std::function<Eigen::Matrix3d(double)>& R_map_imu) const;

  /** \brief Stamps from t0 to t1 at rate_hz. */
  std::vector<double> stamps(double t0, double t1) const;

  const ImuConfig&
  config() const
  {
    return config_;
  }

private:
  ImuConfig config_;
  std::uint64_t seed_;
  struct Wave
  {
    double period, phase, amp;
  };
  std::vector<Wave> wander_;
};

} // namespace sim
} // namespace pcl_penalty_icp
