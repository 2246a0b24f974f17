#include "world_generator_steps.h"

#include <algorithm>
#include <cmath>

namespace pcl_penalty_icp {
namespace sim {
namespace detail {

namespace {

/// Six plane waves whose amplitude is proportional to their wavelength, so each
/// takes an equal share of the slope.
class RollingRelief
{
public:
  explicit RollingRelief(Rng& rng)
  {
    for (int w = 0; w < 6; ++w) {
      const double lambda = rng.uniform(45.0, 220.0);
      const double dir = rng.uniform(0.0, 2.0 * M_PI);
      waves_.push_back(
          {Eigen::Vector2d(std::cos(dir), std::sin(dir)) * (2 * M_PI / lambda),
           lambda / (2 * M_PI),
           rng.uniform(0.0, 2 * M_PI)});
    }
  }

  double
  height(double x, double y) const
  {
    double h = 0.0;
    for (const Wave& w : waves_)
      h += w.amp * std::sin(w.k.x() * x + w.k.y() * y + w.phase);
    return h;
  }

  /// Steepest gradient over every second grid vertex (at least 1e-9, so that it
  /// can divide).
  double
  maxGradient(const GridExtent& g) const
  {
    double max_grad = 1e-9;
    for (int j = 0; j <= g.ny; j += 2)
      for (int i = 0; i <= g.nx; i += 2) {
        const double x = g.lo.x() + i * g.cell, y = g.lo.y() + j * g.cell;
        double gx = 0.0, gy = 0.0;
        for (const Wave& w : waves_) {
          const double c = w.amp * std::cos(w.k.x() * x + w.k.y() * y + w.phase);
          gx += c * w.k.x();
          gy += c * w.k.y();
        }
        max_grad = std::max(max_grad, std::hypot(gx, gy));
      }
    return max_grad;
  }

private:
  struct Wave
  {
    Eigen::Vector2d k;
    double amp, phase;
  };
  std::vector<Wave> waves_;
};

struct Bump
{
  Eigen::Vector2d xy;
  double height;
};

/// Bumps scattered across a band around every fourth sample of the rough legs.
std::vector<Bump>
drawBumps(const TerrainConfig& tc, const Route& route, Rng& rng)
{
  std::vector<Bump> bumps;
  const auto& samples = route.samples();
  for (std::size_t k = 0; k < samples.size(); k += 4) {
    const RouteLeg& leg = route.legs()[samples[k].leg];
    if (leg.roughness <= 0.0)
      continue;
    const double band = leg.clearing_half_width_m + 12.0;
    // Expected bumps in a 1 m x (2 band) strip.
    const double expected = leg.roughness * tc.bumps_per_100m2 * 2.0 * band / 100.0;
    int count = static_cast<int>(expected);
    if (rng.bernoulli(expected - count))
      ++count;
    const double h = samples[k].heading;
    const Eigen::Vector2d across(-std::sin(h), std::cos(h));
    for (int b = 0; b < count; ++b)
      bumps.push_back({samples[k].xy + rng.uniform(-band, band) * across,
                       rng.uniform(tc.bump_height_min_m, tc.bump_height_max_m)});
  }
  return bumps;
}

/// Sum of Gaussian bumps, bucketed so that a height sums only the bumps within
/// 3 sigma.
class BumpField
{
public:
  BumpField(std::vector<Bump> bumps, const GridExtent& g, double sigma)
  : bumps_(std::move(bumps))
  , lo_(g.lo)
  , sigma_(sigma)
  , bnx_(static_cast<int>(std::ceil((g.hi.x() - g.lo.x()) / kBucket)) + 1)
  , bny_(static_cast<int>(std::ceil((g.hi.y() - g.lo.y()) / kBucket)) + 1)
  , reach_(static_cast<int>(std::ceil(3.0 * sigma / kBucket)))
  , buckets_(static_cast<std::size_t>(bnx_) * bny_)
  {
    for (std::size_t b = 0; b < bumps_.size(); ++b) {
      const int bi = std::clamp(
          static_cast<int>((bumps_[b].xy.x() - lo_.x()) / kBucket), 0, bnx_ - 1);
      const int bj = std::clamp(
          static_cast<int>((bumps_[b].xy.y() - lo_.y()) / kBucket), 0, bny_ - 1);
      buckets_[static_cast<std::size_t>(bj) * bnx_ + bi].push_back(static_cast<int>(b));
    }
  }

  double
  height(double x, double y) const
  {
    const int bi = static_cast<int>((x - lo_.x()) / kBucket);
    const int bj = static_cast<int>((y - lo_.y()) / kBucket);
    const double sigma = sigma_;
    double h = 0.0;
    for (int j = std::max(0, bj - reach_); j <= std::min(bny_ - 1, bj + reach_); ++j)
      for (int i = std::max(0, bi - reach_); i <= std::min(bnx_ - 1, bi + reach_); ++i)
        for (int b : buckets_[static_cast<std::size_t>(j) * bnx_ + i]) {
          const double d2 = (bumps_[b].xy - Eigen::Vector2d(x, y)).squaredNorm();
          if (d2 < 9.0 * sigma * sigma)
            h += bumps_[b].height * std::exp(-0.5 * d2 / (sigma * sigma));
        }
    return h;
  }

private:
  static constexpr double kBucket = 4.0; ///< m
  std::vector<Bump> bumps_;
  Eigen::Vector2d lo_;
  double sigma_;
  int bnx_, bny_, reach_;
  std::vector<std::vector<int>> buckets_;
};

} // namespace

Terrain
snowTerrain(const TerrainConfig& config,
            const Route& route,
            const GridExtent& extent,
            Rng& rng)
{
  const RollingRelief rolling(rng);
  const double relief_scale
      = std::tan(config.max_slope_deg * M_PI / 180.0) / rolling.maxGradient(extent);
  const BumpField bumps(drawBumps(config, route, rng), extent, config.bump_radius_m);
  return Terrain(extent.lo.x(),
                 extent.lo.y(),
                 extent.cell,
                 extent.nx,
                 extent.ny,
                 [&](double x, double y) {
                   return relief_scale * rolling.height(x, y) + bumps.height(x, y);
                 });
}

} // namespace detail
} // namespace sim
} // namespace pcl_penalty_icp
