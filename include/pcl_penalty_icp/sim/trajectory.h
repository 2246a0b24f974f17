/**
 * \file trajectory.h
 * \brief Ground-truth 6-DoF motion of the sleigh body along a route: speed profile with
 *        bounded acceleration and standstills, attitude following the snow under the
 *        sleigh's four contact points, plus vibration (stronger when towed by a
 *        snowmobile and on rough legs).
 */
#pragma once

#include <pcl_penalty_icp/sim/route.h>
#include <pcl_penalty_icp/sim/terrain.h>

#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

namespace pcl_penalty_icp {
namespace sim {

struct MotionConfig
{
  double ride_height_m = 0.25;   ///< body origin above the mean contact height
  double contact_length_m = 1.8; ///< front-back distance of the runners' contacts
  double contact_width_m = 0.9;
  double accel_mps2 = 0.7;               ///< speed changes and braking
  double standstill_start_s = 4.0;       ///< at rest before moving
  double standstill_end_s = 4.0;         ///< at rest after arriving
  double vibration_snowmobile_deg = 0.5; ///< roll/pitch vibration amplitude
  double vibration_walking_deg = 0.25;
  double vibration_rough_gain = 2.5; ///< multiplier at roughness 1

  void validate() const;
};

class Trajectory
{
public:
  Trajectory(const Route& route,
             const Terrain& terrain,
             const std::vector<RouteStop>& stops,
             const MotionConfig& config,
             std::uint64_t seed,
             double start_stamp = 0.0);

  double
  startStamp() const
  {
    return start_stamp_;
  }
  double
  endStamp() const
  {
    return start_stamp_ + times_.back() + config_.standstill_end_s;
  }
  double
  duration() const
  {
    return endStamp() - start_stamp_;
  }

  /** \brief Ground truth T_map_body at an absolute stamp (clamped to the run). */
  Eigen::Isometry3d T_map_body(double stamp) const;
  /** \brief Arc length travelled at `stamp`. */
  double arcLengthAt(double stamp) const;
  /** \brief Speed along the route at `stamp` (m/s). */
  double speedAt(double stamp) const;
  /** \brief First stamp at which arc length `s` is reached. */
  double stampAtArcLength(double s) const;

private:
  const Route* route_;
  const Terrain* terrain_;
  MotionConfig config_;
  double start_stamp_;
  std::vector<double> s_;     ///< arc length knots
  std::vector<double> times_; ///< time (from the start of motion + standstill) per knot
  std::vector<double> vib_amp_; ///< vibration amplitude (rad) per knot, smoothed
  struct Wave
  {
    double freq, phase, amp;
  };
  std::vector<Wave> roll_, pitch_, yaw_, bounce_;
};

} // namespace sim
} // namespace pcl_penalty_icp
