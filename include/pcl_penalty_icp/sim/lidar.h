/**
 * \file lidar.h
 * \brief A spinning multi-beam lidar (Robosense RS-16 by default) cast into a World.
 *
 * Lidar frame: z along the rotation axis, x at azimuth 0, y = z x x. The head spins
 * clockwise seen from +z (azimuth of column k is -k * step), one revolution per scan;
 * column k is fired at stamp + k / (columns * rate). The mount's tilt lives in the
 * platform (PlatformConfig), not here.
 */
#pragma once

#include <pcl_penalty_icp/sim/world.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>

#include <cstdint>
#include <functional>
#include <vector>

namespace pcl_penalty_icp {
namespace sim {

/** \brief Sensor parameters (RS-16 defaults). */
struct LidarConfig
{
  int num_beams = 16;
  double min_elevation_deg = -15.0;
  double max_elevation_deg = 15.0;
  double azimuth_step_deg = 0.2;
  double rate_hz = 10.0;
  double min_range_m = 0.4;
  double max_range_m = 150.0;
  double range_noise_m = 0.025; ///< 1-sigma along the beam

  /** \brief Throws std::invalid_argument with a clear message on a bad value. */
  void validate() const;
};

/** \brief One simulated scan (points in the lidar frame at their firing time). */
struct LidarScan
{
  pcl::PointCloud<pcl::PointXYZI> cloud;
  std::vector<float> point_time; ///< s from the stamp; empty without motion distortion
  std::size_t num_rays = 0;
  std::size_t num_snow = 0; ///< returns from falling snow
};

/** \brief Pose of the lidar in the map at an absolute stamp: T_map_lidar(t). */
using PoseAt = std::function<Eigen::Isometry3d(double stamp)>;

class Lidar
{
public:
  explicit Lidar(const LidarConfig& config = LidarConfig());

  const LidarConfig&
  config() const
  {
    return config_;
  }
  int
  numColumns() const
  {
    return columns_;
  }
  std::size_t
  numRays() const
  {
    return static_cast<std::size_t>(columns_) * config_.num_beams;
  }
  double
  period() const
  {
    return 1.0 / config_.rate_hz;
  }
  /** \brief Unit direction of (beam, column) in the lidar frame. */
  Eigen::Vector3d direction(int beam, int column) const;
  /** \brief Firing time of a column relative to the scan stamp. */
  double
  columnTime(int column) const
  {
    return column * period() / columns_;
  }

  /** \brief Casts one revolution starting at `stamp`. With `motion_distortion` each
   * column is fired from the pose at its own time and the points stay in the lidar
   * frame of that time (as a real sensor reports them), with per-point times; without
   * it every column uses the pose at `stamp`. `snow_rate` is the probability that a
   * ray returns from a falling flake 0.5-12 m away. The result depends only on the
   * arguments (the noise comes from `seed`), not on the number of threads. */
  LidarScan scan(const World& world,
                 const PoseAt& T_map_lidar,
                 double stamp,
                 std::uint64_t seed,
                 bool motion_distortion = false,
                 double snow_rate = 0.0) const;

private:
  LidarConfig config_;
  int columns_ = 0;
  std::vector<Eigen::Vector3d> directions_; ///< column-major: column * beams + beam
};

} // namespace sim
} // namespace pcl_penalty_icp
