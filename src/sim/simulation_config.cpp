#include <pcl_penalty_icp/sim/simulation_config.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace pcl_penalty_icp {
namespace sim {

void
SimulationConfig::validate() const
{
  auto bad = [](const std::string& what) {
    throw std::invalid_argument("sim::SimulationConfig: " + what);
  };
  if (every_n < 1)
    bad("every_n must be >= 1 (got " + std::to_string(every_n) + ")");
  if (!(snow_rate >= 0.0 && snow_rate <= 1.0))
    bad("snow_rate is a probability per ray and must lie in [0, 1] (got "
        + std::to_string(snow_rate) + ")");
  if (!std::isfinite(start_stamp) || start_stamp < 0.0)
    bad("start_stamp must be finite and >= 0");
  if (!std::isfinite(start_heading_deg))
    bad("start_heading_deg must be finite");
  if (route.empty())
    bad("the route is empty (it needs at least one leg)");
  Route::validate(route);
  double length = 0.0;
  for (const RouteLeg& l : route)
    length += l.length_m;
  for (const RouteStop& s : stops)
    if (!(s.at_m >= 0.0 && s.at_m <= length && s.duration_s >= 0.0))
      bad("stop at " + std::to_string(s.at_m) + " m must lie on the route (0.."
          + std::to_string(length) + " m) with a duration >= 0");
  if (open_straight_leg < -1 || open_straight_leg >= static_cast<int>(route.size()))
    bad("open_straight_leg must be -1 or a leg index");
  if (!enu_origin_lat_lon_alt.allFinite()
      || std::abs(enu_origin_lat_lon_alt.x()) > 90.0)
    bad("enu_origin_lat_lon_alt must be a finite (lat, lon, alt)");
  world.validate();
  lidar.validate();
  platform.validate();
  motion.validate();
  gnss.validate();
  imu.validate();
}

} // namespace sim
} // namespace pcl_penalty_icp
