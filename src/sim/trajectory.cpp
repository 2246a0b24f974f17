#include <pcl_penalty_icp/sim/random.h>
#include <pcl_penalty_icp/sim/trajectory.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pcl_penalty_icp {
namespace sim {

void
MotionConfig::validate() const
{
  auto bad = [](const std::string& what) {
    throw std::invalid_argument("sim::MotionConfig: " + what);
  };
  if (!(ride_height_m >= 0.0))
    bad("ride_height_m must be >= 0");
  if (!(contact_length_m > 0.0 && contact_width_m > 0.0))
    bad("contact length and width must be > 0");
  if (!(accel_mps2 > 0.0))
    bad("accel_mps2 must be > 0");
  if (!(standstill_start_s >= 0.0 && standstill_end_s >= 0.0))
    bad("standstill durations must be >= 0");
  if (!(vibration_snowmobile_deg >= 0.0 && vibration_walking_deg >= 0.0
        && vibration_rough_gain >= 0.0))
    bad("vibration amplitudes must be >= 0");
}

Trajectory::Trajectory(const Route& route,
                       const Terrain& terrain,
                       const std::vector<RouteStop>& stops,
                       const MotionConfig& config,
                       std::uint64_t seed,
                       double start_stamp)
: route_(&route)
, terrain_(&terrain)
, config_(config)
, start_stamp_(start_stamp)
{
  config_.validate();
  const auto& samples = route.samples();
  const std::size_t n = samples.size();
  // Stops are given on the nominal (sum of legs) length; closing the loop shortens
  // the route a little, so they are clamped onto it.
  for (const RouteStop& st : stops)
    if (!(st.at_m >= 0.0 && st.duration_s >= 0.0))
      throw std::invalid_argument(
          "sim::Trajectory: a stop must lie at >= 0 m with a duration >= 0");

  // Speed caps: the leg's speed, zero at the ends and at the stops.
  std::vector<double> v(n);
  std::vector<double> dwell(n, 0.0);
  for (std::size_t k = 0; k < n; ++k)
    v[k] = route.legs()[samples[k].leg].speed_mps;
  v.front() = v.back() = 0.0;
  for (const RouteStop& st : stops) {
    std::size_t best = 0;
    const double at = std::min(st.at_m, route.length());
    for (std::size_t k = 0; k < n; ++k)
      if (std::abs(samples[k].s - at) < std::abs(samples[best].s - at))
        best = k;
    v[best] = 0.0;
    dwell[best] += st.duration_s;
  }
  // Bounded acceleration: forward then backward pass, v^2 <= v0^2 + 2 a ds.
  const double a = config_.accel_mps2;
  for (std::size_t k = 1; k < n; ++k)
    v[k] = std::min(
        v[k],
        std::sqrt(v[k - 1] * v[k - 1] + 2 * a * (samples[k].s - samples[k - 1].s)));
  for (std::size_t k = n - 1; k-- > 0;)
    v[k] = std::min(
        v[k],
        std::sqrt(v[k + 1] * v[k + 1] + 2 * a * (samples[k + 1].s - samples[k].s)));

  // Time knots; a dwell duplicates the knot.
  double t = config_.standstill_start_s;
  s_.push_back(0.0);
  times_.push_back(t);
  for (std::size_t k = 1; k < n; ++k) {
    const double ds = samples[k].s - samples[k - 1].s;
    t += ds / std::max(0.5 * (v[k] + v[k - 1]), 1e-3);
    s_.push_back(samples[k].s);
    times_.push_back(t);
    if (dwell[k] > 0.0 && k + 1 < n) {
      t += dwell[k];
      s_.push_back(samples[k].s);
      times_.push_back(t);
    }
  }

  // Vibration amplitude per knot, smoothed over +-5 m so it never jumps.
  std::vector<double> raw(s_.size());
  for (std::size_t k = 0; k < s_.size(); ++k) {
    const RouteLeg& leg = route.legs()[route.legAt(s_[k])];
    const double base = leg.snowmobile ? config_.vibration_snowmobile_deg
                                       : config_.vibration_walking_deg;
    raw[k] = base * M_PI / 180.0
             * (1.0 + (config_.vibration_rough_gain - 1.0) * leg.roughness);
  }
  vib_amp_.resize(raw.size());
  for (std::size_t k = 0; k < raw.size(); ++k) {
    double sum = 0.0;
    int cnt = 0;
    for (std::size_t q = k >= 20 ? k - 20 : 0; q < std::min(raw.size(), k + 21); ++q) {
      sum += raw[q];
      ++cnt;
    }
    vib_amp_[k] = sum / cnt;
  }
  Rng rng(subSeed(seed, Stream::Vibration));
  auto waves = [&](std::vector<Wave>& out) {
    double total = 0.0;
    for (int i = 0; i < 3; ++i) {
      out.push_back(
          {rng.uniform(1.5, 8.0), rng.uniform(0.0, 2 * M_PI), rng.uniform(0.3, 1.0)});
      total += out.back().amp;
    }
    for (Wave& w : out)
      w.amp /= total;
  };
  waves(roll_);
  waves(pitch_);
  waves(yaw_);
  waves(bounce_);
}

double
Trajectory::arcLengthAt(double stamp) const
{
  const double t = stamp - start_stamp_;
  if (t <= times_.front())
    return 0.0;
  if (t >= times_.back())
    return s_.back();
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  const std::size_t k = static_cast<std::size_t>(it - times_.begin());
  const double f = (t - times_[k - 1]) / (times_[k] - times_[k - 1]);
  return s_[k - 1] + f * (s_[k] - s_[k - 1]);
}

double
Trajectory::speedAt(double stamp) const
{
  const double t = stamp - start_stamp_;
  if (t <= times_.front() || t >= times_.back())
    return 0.0;
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  const std::size_t k = static_cast<std::size_t>(it - times_.begin());
  return (s_[k] - s_[k - 1]) / (times_[k] - times_[k - 1]);
}

double
Trajectory::stampAtArcLength(double s) const
{
  const auto it = std::lower_bound(s_.begin(), s_.end(), s);
  if (it == s_.begin())
    return start_stamp_ + times_.front();
  if (it == s_.end())
    return start_stamp_ + times_.back();
  const std::size_t k = static_cast<std::size_t>(it - s_.begin());
  const double f = (s - s_[k - 1]) / std::max(1e-12, s_[k] - s_[k - 1]);
  return start_stamp_ + times_[k - 1] + f * (times_[k] - times_[k - 1]);
}

Eigen::Isometry3d
Trajectory::T_map_body(double stamp) const
{
  const double s = arcLengthAt(stamp);
  const RouteSample rs = route_->at(s);
  const double ch = std::cos(rs.heading), sh = std::sin(rs.heading);
  const Eigen::Vector2d fwd(ch, sh), left(-sh, ch);
  const double hl = 0.5 * config_.contact_length_m, hw = 0.5 * config_.contact_width_m;
  auto h = [&](const Eigen::Vector2d& q) { return terrain_->height(q.x(), q.y()); };
  const double zf = h(rs.xy + hl * fwd), zb = h(rs.xy - hl * fwd);
  const double zl = h(rs.xy + hw * left), zr = h(rs.xy - hw * left);
  // Ry(pitch) with pitch > 0 puts the nose down; Rx(roll) > 0 lifts the left side.
  double pitch = std::atan2(zb - zf, config_.contact_length_m);
  double roll = std::atan2(zl - zr, config_.contact_width_m);
  double yaw = rs.heading;
  double z = 0.25 * (zf + zb + zl + zr) + config_.ride_height_m;

  // Vibration, scaled by the amplitude at s and by how fast the sleigh moves.
  const auto it = std::lower_bound(s_.begin(), s_.end(), s);
  const std::size_t k = std::min<std::size_t>(it - s_.begin(), vib_amp_.size() - 1);
  const RouteLeg& leg = route_->legs()[rs.leg];
  const double motion = std::min(1.0, speedAt(stamp) / std::max(0.5, leg.speed_mps));
  const double amp = vib_amp_[k] * motion;
  const double t = stamp - start_stamp_;
  auto sum = [t](const std::vector<Wave>& ws) {
    double v = 0.0;
    for (const Wave& w : ws)
      v += w.amp * std::sin(2 * M_PI * w.freq * t + w.phase);
    return v;
  };
  roll += amp * sum(roll_);
  pitch += amp * sum(pitch_);
  yaw += 0.3 * amp * sum(yaw_);
  z += 0.6 * amp * sum(bounce_); // ~1 cm per 0.5 deg

  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())
                * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY())
                * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(rs.xy.x(), rs.xy.y(), z);
  return T;
}

} // namespace sim
} // namespace pcl_penalty_icp
