#include <pcl_penalty_icp/sim/imu_model.h>
#include <pcl_penalty_icp/sim/random.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace pcl_penalty_icp {
namespace sim {

void
ImuConfig::validate() const
{
  auto bad = [](const std::string& what) {
    throw std::invalid_argument("sim::ImuConfig: " + what);
  };
  if (!(rate_hz >= 0.0 && rate_hz <= 1000.0))
    bad("rate_hz must lie in [0, 1000] Hz (0 = per scan)");
  if (!(roll_pitch_sigma_deg >= 0.0 && yaw_sigma_deg >= 0.0 && yaw_wander_deg >= 0.0))
    bad("noise levels must be >= 0");
  if (!(yaw_wander_period_s > 0.0))
    bad("yaw_wander_period_s must be > 0");
  if (!(std::abs(yaw_offset_deg) <= 180.0))
    bad("yaw_offset_deg must lie in [-180, 180]");
  if (!(reported_yaw_sigma_deg > 0.0))
    bad("reported_yaw_sigma_deg must be > 0");
  if (heading == io::HeadingReference::True && yaw_offset_deg != 0.0)
    bad("a true-heading IMU (INS) has no yaw_offset_deg");
}

ImuConfig
ImuConfig::ins()
{
  ImuConfig c;
  c.roll_pitch_sigma_deg = 0.03;
  c.yaw_sigma_deg = 0.1;
  c.yaw_offset_deg = 0.0;
  c.yaw_wander_deg = 0.1;
  c.reported_yaw_sigma_deg = 0.1;
  c.heading = io::HeadingReference::True;
  return c;
}

ImuModel::ImuModel(const ImuConfig& config, std::uint64_t seed)
: config_(config)
, seed_(seed)
{
  config_.validate();
  Rng rng(subSeed(seed, Stream::Imu, 1));
  double total = 0.0;
  for (int i = 0; i < 3; ++i) {
    wander_.push_back({config_.yaw_wander_period_s * rng.uniform(0.5, 1.5),
                       rng.uniform(0.0, 2 * M_PI),
                       rng.uniform(0.3, 1.0)});
    total += wander_.back().amp;
  }
  for (Wave& w : wander_)
    w.amp *= config_.yaw_wander_deg * M_PI / 180.0 / total;
}

double
ImuModel::yawErrorAt(double stamp) const
{
  double e = config_.yaw_offset_deg * M_PI / 180.0;
  for (const Wave& w : wander_)
    e += w.amp * std::sin(2 * M_PI * stamp / w.period + w.phase);
  return e;
}

std::vector<double>
ImuModel::stamps(double t0, double t1) const
{
  std::vector<double> out;
  if (config_.rate_hz <= 0.0)
    return out;
  const long n = static_cast<long>(std::floor((t1 - t0) * config_.rate_hz + 1e-9)) + 1;
  for (long k = 0; k < n; ++k)
    out.push_back(t0 + k / config_.rate_hz);
  return out;
}

std::vector<io::ImuSample>
ImuModel::simulate(const std::vector<double>& stamps,
                   const std::function<Eigen::Matrix3d(double)>& R_map_imu) const
{
  Rng rng(subSeed(seed_, Stream::Imu, 2));
  const double srp = config_.roll_pitch_sigma_deg * M_PI / 180.0;
  const double sy = config_.yaw_sigma_deg * M_PI / 180.0;
  std::vector<io::ImuSample> out;
  out.reserve(stamps.size());
  for (double t : stamps) {
    const Eigen::Matrix3d R = R_map_imu(t);
    const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
    const double roll = std::atan2(R(2, 1), R(2, 2));
    const double yaw = std::atan2(R(1, 0), R(0, 0));
    const double nr = rng.normal() * srp, np = rng.normal() * srp,
                 ny = rng.normal() * sy;
    io::ImuSample s;
    s.stamp = t;
    s.orientation
        = Eigen::AngleAxisd(yaw + yawErrorAt(t) + ny, Eigen::Vector3d::UnitZ())
          * Eigen::AngleAxisd(pitch + np, Eigen::Vector3d::UnitY())
          * Eigen::AngleAxisd(roll + nr, Eigen::Vector3d::UnitX());
    s.orientation.normalize();
    s.rpy_stddev
        = Eigen::Vector3d(srp, srp, config_.reported_yaw_sigma_deg * M_PI / 180.0);
    out.push_back(s);
  }
  return out;
}

} // namespace sim
} // namespace pcl_penalty_icp
