#include "number_text.h"
#include <pcl_penalty_icp/sim/random.h>
#include <pcl_penalty_icp/sim/simulation.h>

#include <cmath>
#include <iomanip>
#include <sstream>

namespace pcl_penalty_icp {
namespace sim {

namespace {

using detail::num;

const SimulationConfig&
validated(const SimulationConfig& c)
{
  c.validate();
  return c;
}

} // namespace

Simulation::Simulation(const SimulationConfig& config)
: config_(validated(config))
, lidar_(config.lidar)
{
  route_ = std::make_unique<Route>(config_.route,
                                   config_.start_heading_deg * M_PI / 180.0);
  world_ = std::make_unique<World>(generateWorld(config_.world, *route_, config_.seed));
  trajectory_ = std::make_unique<Trajectory>(*route_,
                                             world_->terrain(),
                                             config_.stops,
                                             config_.motion,
                                             config_.seed,
                                             config_.start_stamp);
  T_body_lidar_ = config_.platform.T_body_lidar();
}

Simulation::~Simulation() = default;

std::size_t
Simulation::numScans() const
{
  return static_cast<std::size_t>(
      std::floor(trajectory_->duration() / lidar_.period() + 1e-9));
}

double
Simulation::scanStamp(std::size_t i) const
{
  return config_.start_stamp + static_cast<double>(i) * lidar_.period();
}

std::vector<std::size_t>
Simulation::writtenScans() const
{
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < numScans();
       i += static_cast<std::size_t>(config_.every_n)) {
    if (config_.max_scans > 0 && out.size() >= config_.max_scans)
      break;
    out.push_back(i);
  }
  return out;
}

Eigen::Isometry3d
Simulation::T_map_scan(double stamp) const
{
  return trajectory_->T_map_body(stamp) * T_body_lidar_;
}

LidarScan
Simulation::scan(std::size_t i) const
{
  const PoseAt pose = [this](double t) { return T_map_scan(t); };
  return lidar_.scan(*world_,
                     pose,
                     scanStamp(i),
                     subSeed(config_.seed, Stream::Lidar, i),
                     config_.motion_distortion,
                     config_.snow_rate);
}

std::vector<GnssSample>
Simulation::gnss() const
{
  GnssModel model(config_.gnss, config_.seed);
  const Eigen::Vector3d antenna = config_.platform.gnss_antenna_body;
  return model.simulate(
      trajectory_->startStamp(),
      trajectory_->endStamp(),
      [&](double t) { return trajectory_->T_map_body(t) * antenna; },
      [&](const Eigen::Vector3d& p) { return world_->skyOcclusion(p); });
}

std::vector<io::ImuSample>
Simulation::imu(const std::vector<double>& scan_stamps) const
{
  ImuModel model(config_.imu, config_.seed);
  const std::vector<double> stamps
      = config_.imu.rate_hz > 0.0
            ? model.stamps(trajectory_->startStamp(), trajectory_->endStamp())
            : scan_stamps;
  const Eigen::Matrix3d R_body_imu = config_.platform.T_body_imu().linear();
  return model.simulate(stamps, [&](double t) {
    return Eigen::Matrix3d(trajectory_->T_map_body(t).linear() * R_body_imu);
  });
}

io::Extrinsics
Simulation::extrinsics() const
{
  io::Extrinsics e;
  e.T_scan_imu = config_.platform.T_scan_imu();
  e.gnss_lever_arm_scan = config_.platform.gnssLeverArmScan();
  return e;
}

std::pair<double, double>
Simulation::openStraightStamps() const
{
  if (config_.open_straight_leg < 0)
    return {-1.0, -1.0};
  const auto k = static_cast<std::size_t>(config_.open_straight_leg);
  return {trajectory_->stampAtArcLength(route_->legStart(k)),
          trajectory_->stampAtArcLength(route_->legEnd(k))};
}

std::map<std::string, std::string>
Simulation::sensorNotes(const std::vector<std::size_t>& written) const
{
  const SimulationConfig& c = config_;
  std::map<std::string, std::string> m;
  m["simulator"] = "pcl_penalty_icp::sim";
  m["lidar_model"] = "Robosense RS-16 (simulated)";
  m["lidar_beams"] = std::to_string(c.lidar.num_beams);
  m["lidar_elevation_deg"]
      = num(c.lidar.min_elevation_deg) + ".." + num(c.lidar.max_elevation_deg);
  m["lidar_azimuth_step_deg"] = num(c.lidar.azimuth_step_deg);
  m["lidar_rate_hz"] = num(c.lidar.rate_hz);
  m["lidar_range_m"] = num(c.lidar.min_range_m) + ".." + num(c.lidar.max_range_m);
  m["lidar_range_noise_m"] = num(c.lidar.range_noise_m);
  m["lidar_tilt_deg"] = num(c.platform.lidar_tilt_deg);
  m["lidar_rotation"] = "clockwise from +z; column k fired at stamp + k/(columns*rate)";
  m["motion_distortion"] = c.motion_distortion ? "true" : "false";
  m["snow_rate"] = num(c.snow_rate);
  m["every_n"] = std::to_string(c.every_n);
  m["frames"] = "map=ENU; body x fwd y left z up; scan=lidar, R_body_lidar=Ry(tilt); "
                "imu=body axes; R_world_imu = Rz(imu_yaw_offset) R_map_imu";
  m["imu_yaw_offset_deg"] = num(c.imu.yaw_offset_deg);
  m["imu_yaw_wander_deg"] = num(c.imu.yaw_wander_deg);
  m["imu_roll_pitch_sigma_deg"] = num(c.imu.roll_pitch_sigma_deg);
  m["imu_rate_hz"] = num(c.imu.rate_hz);
  m["gnss_rate_hz"] = num(c.gnss.rate_hz);
  m["gnss_optimistic"] = c.gnss.optimistic ? "true" : "false";
  m["gnss_optimistic_factor"] = num(c.gnss.optimistic ? c.gnss.optimistic_factor : 1.0);
  m["route_length_m"] = num(route_->length());
  m["duration_s"] = num(trajectory_->duration());
  m["scans_in_run"] = std::to_string(numScans());
  std::string stops;
  for (const RouteStop& s : c.stops) {
    const double t0 = trajectory_->stampAtArcLength(s.at_m);
    stops += (stops.empty() ? "" : ";") + num(t0) + ".." + num(t0 + s.duration_s);
  }
  m["stops_stamps"] = stops;
  const auto [t0, t1] = openStraightStamps();
  if (t0 >= 0.0) {
    m["open_straight_leg"] = c.route[c.open_straight_leg].label;
    m["open_straight_start_stamp"] = num(t0);
    m["open_straight_end_stamp"] = num(t1);
    long first = -1, last = -1;
    for (std::size_t k = 0; k < written.size(); ++k) {
      const double t = scanStamp(written[k]);
      if (t >= t0 && t <= t1) {
        if (first < 0)
          first = static_cast<long>(k);
        last = static_cast<long>(k);
      }
    }
    m["open_straight_first_scan"] = std::to_string(first);
    m["open_straight_last_scan"] = std::to_string(last);
  }
  return m;
}

} // namespace sim
} // namespace pcl_penalty_icp
