#include <pcl_penalty_icp/sim/route.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pcl_penalty_icp {
namespace sim {

void
Route::validate(const std::vector<RouteLeg>& legs)
{
  if (legs.empty())
    throw std::invalid_argument("sim: the route is empty (it needs at least one leg)");
  for (std::size_t k = 0; k < legs.size(); ++k) {
    const RouteLeg& l = legs[k];
    const std::string who
        = "sim: route leg " + std::to_string(k) + " ('" + l.label + "')";
    if (!(l.length_m > 0.0) || !std::isfinite(l.length_m))
      throw std::invalid_argument(who + " must have a positive length, got "
                                  + std::to_string(l.length_m) + " m");
    if (!(l.speed_mps > 0.0) || !std::isfinite(l.speed_mps))
      throw std::invalid_argument(who + " must have a positive speed, got "
                                  + std::to_string(l.speed_mps) + " m/s");
    if (!(l.stems_per_ha >= 0.0) || !std::isfinite(l.stems_per_ha))
      throw std::invalid_argument(who + " has a negative tree density ("
                                  + std::to_string(l.stems_per_ha) + " stems/ha)");
    if (l.stems_per_ha > 10000.0)
      throw std::invalid_argument(who + " has an implausible tree density ("
                                  + std::to_string(l.stems_per_ha)
                                  + " stems/ha, at most 10000)");
    if (!(l.clearing_half_width_m >= 0.0))
      throw std::invalid_argument(who + " has a negative clearing half-width");
    if (!(l.corridor_half_width_m >= l.clearing_half_width_m))
      throw std::invalid_argument(
          who + ": the corridor must be at least as wide as the clearing");
    if (!(l.roughness >= 0.0 && l.roughness <= 1.0))
      throw std::invalid_argument(who + " roughness must lie in [0, 1]");
    if (!std::isfinite(l.turn_deg))
      throw std::invalid_argument(who + " has a non-finite turn");
  }
}

Route::Route(const std::vector<RouteLeg>& legs, double start_heading_rad, double step)
: legs_(legs)
{
  validate(legs);
  if (!(step > 0.0))
    throw std::invalid_argument("sim::Route: the sampling step must be > 0");
  // Integrate constant-curvature legs.
  std::vector<RouteSample> raw;
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  double heading = start_heading_rad;
  double s = 0.0;
  raw.push_back({p, heading, 0.0, 0});
  for (std::size_t k = 0; k < legs.size(); ++k) {
    const int n = std::max(1, static_cast<int>(std::ceil(legs[k].length_m / step)));
    const double ds = legs[k].length_m / n;
    const double dh = legs[k].turn_deg * M_PI / 180.0 / n;
    for (int i = 0; i < n; ++i) {
      const double mid = heading + 0.5 * dh;
      p += ds * Eigen::Vector2d(std::cos(mid), std::sin(mid));
      heading += dh;
      s += ds;
      raw.push_back({p, heading, s, static_cast<int>(k)});
    }
  }
  // Close the loop: spread the end gap linearly over the length.
  const Eigen::Vector2d gap = raw.back().xy - raw.front().xy;
  const double total = raw.back().s;
  for (auto& r : raw)
    r.xy -= (r.s / total) * gap;
  // Recompute arc length and headings from the corrected polyline.
  samples_ = raw;
  samples_[0].s = 0.0;
  for (std::size_t i = 1; i < samples_.size(); ++i)
    samples_[i].s = samples_[i - 1].s + (samples_[i].xy - samples_[i - 1].xy).norm();
  const std::size_t n = samples_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d a = samples_[i == 0 ? n - 2 : i - 1].xy;
    const Eigen::Vector2d b = samples_[i + 1 == n ? 1 : i + 1].xy;
    samples_[i].heading = std::atan2(b.y() - a.y(), b.x() - a.x());
  }
  leg_start_.assign(legs.size() + 1, 0.0);
  for (std::size_t i = 1; i < n; ++i)
    if (samples_[i].leg != samples_[i - 1].leg)
      leg_start_[samples_[i].leg] = samples_[i - 1].s;
  leg_start_.back() = samples_.back().s;
}

RouteSample
Route::at(double s) const
{
  s = std::clamp(s, 0.0, length());
  auto it = std::lower_bound(samples_.begin(),
                             samples_.end(),
                             s,
                             [](const RouteSample& a, double v) { return a.s < v; });
  if (it == samples_.begin())
    return samples_.front();
  if (it == samples_.end())
    return samples_.back();
  const RouteSample& b = *it;
  const RouteSample& a = *(it - 1);
  const double f = b.s > a.s ? (s - a.s) / (b.s - a.s) : 0.0;
  RouteSample r;
  r.xy = a.xy + f * (b.xy - a.xy);
  const double dh = std::remainder(b.heading - a.heading, 2.0 * M_PI);
  r.heading = a.heading + f * dh;
  r.s = s;
  r.leg = b.leg;
  return r;
}

int
Route::legAt(double s) const
{
  for (std::size_t k = 0; k + 1 < leg_start_.size(); ++k)
    if (s < leg_start_[k + 1])
      return static_cast<int>(k);
  return static_cast<int>(legs_.size()) - 1;
}

} // namespace sim
} // namespace pcl_penalty_icp
