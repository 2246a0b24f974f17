/**
 * \file simulation.h
 * \brief A simulation in memory: route, world, ground-truth trajectory and sensors
 *        built from one SimulationConfig. The evaluation side uses it for the true
 *        surfaces (world().distanceToSurface) and the true poses (T_map_scan).
 */
#pragma once

#include <pcl_penalty_icp/io/frame.h>
#include <pcl_penalty_icp/sim/simulation_config.h>

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace pcl_penalty_icp {
namespace sim {

class Simulation
{
public:
  /** \brief Validates the config (std::invalid_argument) and builds everything. */
  explicit Simulation(const SimulationConfig& config);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  const SimulationConfig&
  config() const
  {
    return config_;
  }
  const Route&
  route() const
  {
    return *route_;
  }
  const World&
  world() const
  {
    return *world_;
  }
  const Trajectory&
  trajectory() const
  {
    return *trajectory_;
  }
  const Lidar&
  lidar() const
  {
    return lidar_;
  }

  /** \brief Scans in the whole run at the lidar rate. */
  std::size_t numScans() const;
  /** \brief Stamp of full-rate scan i (start of its revolution). */
  double scanStamp(std::size_t i) const;
  /** \brief Full-rate indices of the scans a dataset holds (every_n, max_scans). */
  std::vector<std::size_t> writtenScans() const;

  /** \brief Ground truth T_map_scan (lidar frame) at any stamp of the run. */
  Eigen::Isometry3d T_map_scan(double stamp) const;
  /** \brief Full-rate scan i, deterministic (sub-seed of the scan index). */
  LidarScan scan(std::size_t i) const;

  std::vector<GnssSample> gnss() const;
  /** \brief IMU records (rate_hz, or at `scan_stamps` when rate_hz is 0). */
  std::vector<io::ImuSample> imu(const std::vector<double>& scan_stamps) const;
  io::Extrinsics extrinsics() const;
  /** \brief Stamps of the start and end of the open straight leg (or -1, -1). */
  std::pair<double, double> openStraightStamps() const;
  /** \brief Free-form notes for the manifest: `imu_yaw_offset_deg` (the true
   * magnetometer offset), `open_straight_first_scan` / `open_straight_last_scan`
   * (indices among the written scans, -1 when none falls on the stretch) and
   * `open_straight_start_stamp` / `_end_stamp`, `stops_stamps` ("t0..t1;..."),
   * sensor parameters and frame conventions. */
  std::map<std::string, std::string>
  sensorNotes(const std::vector<std::size_t>& written) const;

private:
  SimulationConfig config_;
  std::unique_ptr<Route> route_;
  std::unique_ptr<World> world_;
  std::unique_ptr<Trajectory> trajectory_;
  Lidar lidar_;
  Eigen::Isometry3d T_body_lidar_;
};

} // namespace sim
} // namespace pcl_penalty_icp
