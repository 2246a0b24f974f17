/**
 * \file simulation_config.h
 * \brief Everything that defines a simulated dataset, and the built-in presets.
 */
#pragma once

#include <pcl_penalty_icp/sim/gnss_model.h>
#include <pcl_penalty_icp/sim/imu_model.h>
#include <pcl_penalty_icp/sim/lidar.h>
#include <pcl_penalty_icp/sim/platform.h>
#include <pcl_penalty_icp/sim/route.h>
#include <pcl_penalty_icp/sim/trajectory.h>
#include <pcl_penalty_icp/sim/world_generator.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pcl_penalty_icp {
namespace sim {

/** \brief A whole simulation. Start from presetConfig() and change what you need; the
 * magnetometer offset is `imu.yaw_offset_deg`, the optimistic GNSS report
 * `gnss.optimistic`. */
struct SimulationConfig
{
  std::string preset = "custom"; ///< recorded in the manifest
  std::string name;              ///< dataset name ("" = "sim_<preset>")
  std::uint64_t seed = 1;
  int every_n = 1;           ///< write one scan in N (GNSS/IMU streams stay complete)
  std::size_t max_scans = 0; ///< stop after this many written scans (0 = all)
  double snow_rate = 0.0;    ///< probability per ray of a falling-flake return
  /// Per-column poses and per-point times, as a real spinning lidar reports them (on
  /// by default: real sensors distort; the mapper deskews, ScanConfig::deskew).
  bool motion_distortion = true;
  double start_stamp = 1551398400.0; ///< s (2019-03-01 UTC)
  double start_heading_deg = 0.0;    ///< ENU heading of the first leg
  std::vector<RouteLeg> route;
  std::vector<RouteStop> stops;
  int open_straight_leg = -1; ///< the preset's open straight stretch (-1: none)
  /// Geodetic origin of the ENU map frame (Foret Montmorency, Quebec).
  Eigen::Vector3d enu_origin_lat_lon_alt{47.3216, -71.1473, 670.0};
  WorldConfig world;
  LidarConfig lidar;
  PlatformConfig platform;
  MotionConfig motion;
  GnssConfig gnss;
  ImuConfig imu;

  /** \brief Throws std::invalid_argument whose message names the bad field. */
  void validate() const;
};

/** \brief "mini" (480 m loop), "lake" (0.8 km), "forest" (1.3 km, dense and rough)
 * or "skidoo" (2 km snowmobile trail, clear GNSS); throws std::invalid_argument
 * naming the known presets otherwise. */
SimulationConfig presetConfig(const std::string& name);

/** \brief The names presetConfig() accepts. */
std::vector<std::string> presetNames();

} // namespace sim
} // namespace pcl_penalty_icp
