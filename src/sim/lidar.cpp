#include <pcl_penalty_icp/sim/lidar.h>
#include <pcl_penalty_icp/sim/random.h>
// Header only (no link to the registration library): carries exceptions out of the
// ray-casting region.
#include <pcl_penalty_icp/omp_exception.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pcl_penalty_icp {
namespace sim {

void
LidarConfig::validate() const
{
  auto bad = [](const std::string& what) {
    throw std::invalid_argument("sim::LidarConfig: " + what);
  };
  if (num_beams <= 0)
    bad("num_beams must be > 0 (got " + std::to_string(num_beams) + ")");
  if (num_beams > 256)
    bad("num_beams must be <= 256");
  if (!(min_elevation_deg >= -90.0 && max_elevation_deg <= 90.0
        && min_elevation_deg <= max_elevation_deg))
    bad("elevations must satisfy -90 <= min <= max <= 90 deg");
  if (num_beams > 1 && !(max_elevation_deg > min_elevation_deg))
    bad("several beams need max_elevation_deg > min_elevation_deg");
  if (!(azimuth_step_deg >= 0.01 && azimuth_step_deg <= 90.0))
    bad("azimuth_step_deg must lie in [0.01, 90] deg");
  if (!(rate_hz > 0.0 && rate_hz <= 100.0))
    bad("rate_hz must lie in (0, 100] Hz");
  if (!(min_range_m >= 0.0 && max_range_m > min_range_m))
    bad("ranges must satisfy 0 <= min_range_m < max_range_m");
  if (!(range_noise_m >= 0.0))
    bad("range_noise_m must be >= 0");
}

Lidar::Lidar(const LidarConfig& config)
: config_(config)
{
  config_.validate();
  columns_
      = std::max(1, static_cast<int>(std::lround(360.0 / config_.azimuth_step_deg)));
  const int nb = config_.num_beams;
  directions_.resize(numRays());
  for (int c = 0; c < columns_; ++c) {
    const double az = -2.0 * M_PI * c / columns_;
    for (int b = 0; b < nb; ++b) {
      const double el
          = (nb == 1 ? config_.min_elevation_deg
                     : config_.min_elevation_deg
                           + (config_.max_elevation_deg - config_.min_elevation_deg) * b
                                 / (nb - 1))
            * M_PI / 180.0;
      directions_[static_cast<std::size_t>(c) * nb + b] = Eigen::Vector3d(
          std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    }
  }
}

Eigen::Vector3d
Lidar::direction(int beam, int column) const
{
  return directions_.at(static_cast<std::size_t>(column) * config_.num_beams + beam);
}

namespace {

double
baseIntensity(Material m)
{
  switch (m) {
  case Material::Snow:
    return 120.0;
  case Material::Bark:
    return 38.0;
  case Material::Foliage:
    return 24.0;
  case Material::Wall:
    return 70.0;
  case Material::Flake:
    return 6.0;
  }
  return 50.0;
}

} // namespace

LidarScan
Lidar::scan(const World& world,
            const PoseAt& T_map_lidar,
            double stamp,
            std::uint64_t seed,
            bool motion_distortion,
            double snow_rate) const
{
  const std::size_t n = numRays();
  const int nb = config_.num_beams;
  // All the randomness of the scan, drawn sequentially before the parallel loop.
  Rng rng(seed);
  std::vector<float> range_noise(n), intensity_noise(n), snow_range(n, -1.0f);
  for (std::size_t k = 0; k < n; ++k) {
    range_noise[k] = static_cast<float>(rng.normal() * config_.range_noise_m);
    intensity_noise[k] = static_cast<float>(rng.normal() * 3.0);
  }
  if (snow_rate > 0.0)
    for (std::size_t k = 0; k < n; ++k)
      if (rng.uniform() < snow_rate)
        snow_range[k] = static_cast<float>(
            std::min(12.0, 0.5 - 2.5 * std::log(1.0 - rng.uniform())));

  std::vector<float> range(n, -1.0f), intensity(n, 0.0f);
  std::vector<unsigned char> is_snow(n, 0);
  const Eigen::Isometry3d T0 = T_map_lidar(stamp);
  OmpExceptionGuard guard;
#pragma omp parallel for schedule(dynamic, 8)
  for (int c = 0; c < columns_; ++c) {
    guard.run([&] {
      const Eigen::Isometry3d T
          = motion_distortion ? T_map_lidar(stamp + columnTime(c)) : T0;
      Ray ray;
      ray.origin = T.translation();
      for (int b = 0; b < nb; ++b) {
        const std::size_t k = static_cast<std::size_t>(c) * nb + b;
        ray.direction = T.linear() * directions_[k];
        const RayHit hit = world.castRay(ray, config_.max_range_m + 1.0, 1e-3);
        double r = hit.hit ? hit.range : -1.0;
        double base = 0.0, cosine = 1.0;
        if (hit.hit) {
          base = baseIntensity(hit.material);
          cosine = std::abs(hit.normal.dot(ray.direction));
        }
        if (snow_range[k] > 0.0f && (r < 0.0 || snow_range[k] < r)) {
          r = snow_range[k];
          base = baseIntensity(Material::Flake);
          cosine = 1.0;
          is_snow[k] = 1;
        }
        if (r < 0.0)
          continue;
        const double measured = r + range_noise[k];
        if (measured < config_.min_range_m || measured > config_.max_range_m)
          continue;
        range[k] = static_cast<float>(measured);
        const double value = base * (0.35 + 0.65 * std::sqrt(cosine)) / (1.0 + r / 80.0)
                             + intensity_noise[k];
        intensity[k] = static_cast<float>(std::round(std::clamp(value, 0.0, 255.0)));
      }
    });
  }
  guard.rethrow();

  LidarScan out;
  out.num_rays = n;
  out.cloud.reserve(n);
  if (motion_distortion)
    out.point_time.reserve(n);
  for (int c = 0; c < columns_; ++c)
    for (int b = 0; b < nb; ++b) {
      const std::size_t k = static_cast<std::size_t>(c) * nb + b;
      if (range[k] < 0.0f)
        continue;
      const Eigen::Vector3d p = static_cast<double>(range[k]) * directions_[k];
      pcl::PointXYZI pt;
      pt.x = static_cast<float>(p.x());
      pt.y = static_cast<float>(p.y());
      pt.z = static_cast<float>(p.z());
      pt.intensity = intensity[k];
      out.cloud.push_back(pt);
      if (motion_distortion)
        out.point_time.push_back(static_cast<float>(columnTime(c)));
      out.num_snow += is_snow[k];
    }
  out.cloud.width = static_cast<std::uint32_t>(out.cloud.size());
  out.cloud.height = 1;
  out.cloud.is_dense = true;
  return out;
}

} // namespace sim
} // namespace pcl_penalty_icp
