#include <pcl_penalty_icp/sim/random.h>
#include <pcl_penalty_icp/sim/world_generator.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace pcl_penalty_icp {
namespace sim {

void
WorldConfig::validate() const
{
  auto bad = [](const std::string& what) {
    throw std::invalid_argument("sim::WorldConfig: " + what);
  };
  if (!(cell_size_m > 0.05 && cell_size_m <= 10.0))
    bad("cell_size_m must lie in (0.05, 10] m");
  if (!(margin_m >= 0.0))
    bad("margin_m must be >= 0");
  if (num_buildings < 0)
    bad("num_buildings must be >= 0");
  if (!(terrain.max_slope_deg >= 0.0 && terrain.max_slope_deg < 60.0))
    bad("terrain.max_slope_deg must lie in [0, 60)");
  if (!(terrain.bump_height_min_m >= 0.0
        && terrain.bump_height_max_m >= terrain.bump_height_min_m))
    bad("terrain bump heights must satisfy 0 <= min <= max");
  if (!(terrain.bump_radius_m > 0.0))
    bad("terrain.bump_radius_m must be > 0");
  if (!(terrain.bumps_per_100m2 >= 0.0))
    bad("terrain.bumps_per_100m2 must be >= 0 (negative density)");
  if (!(trees.height_min_m > 0.0 && trees.height_max_m >= trees.height_min_m))
    bad("tree heights must satisfy 0 < min <= max");
  if (!(trees.trunk_radius_min_m > 0.0
        && trees.trunk_radius_max_m >= trees.trunk_radius_min_m))
    bad("trunk radii must satisfy 0 < min <= max");
  if (!(trees.whorl_spacing_m > 0.05))
    bad("trees.whorl_spacing_m must be > 0.05 m");
  if (trees.branches_per_whorl < 0)
    bad("trees.branches_per_whorl must be >= 0");
  if (!(trees.branch_radius_m > 0.0) || !(trees.crown_radius_fraction >= 0.0))
    bad("branch radius must be > 0 and the crown radius fraction >= 0");
}

namespace {

/// Nearest route sample per grid cell (stamped within each leg's corridor).
class RouteField
{
public:
  RouteField(const Route& route, const Terrain& grid, double margin)
  : route_(route)
  , grid_(grid)
  {
    const std::size_t n = static_cast<std::size_t>(grid.nx()) * grid.ny();
    dist_.assign(n, std::numeric_limits<float>::infinity());
    index_.assign(n, -1);
    const auto& samples = route.samples();
    const double c = grid.cellSize();
    for (std::size_t k = 0; k < samples.size(); k += 4) {
      const RouteSample& s = samples[k];
      const double radius = route.legs()[s.leg].corridor_half_width_m + margin;
      const int r = static_cast<int>(std::ceil(radius / c));
      const int ci = grid.cellX(s.xy.x()), cj = grid.cellY(s.xy.y());
      for (int j = cj - r; j <= cj + r; ++j)
        for (int i = ci - r; i <= ci + r; ++i) {
          if (!grid.inside(i, j))
            continue;
          const Eigen::Vector2d center(grid.x0() + (i + 0.5) * c,
                                       grid.y0() + (j + 0.5) * c);
          const float d = static_cast<float>((center - s.xy).norm());
          const std::size_t id = static_cast<std::size_t>(j) * grid.nx() + i;
          if (d < dist_[id]) {
            dist_[id] = d;
            index_[id] = static_cast<int>(k);
          }
        }
    }
  }

  /// Distance from xy to the route and the nearest sample (refined around the cell's).
  double
  distance(const Eigen::Vector2d& xy, int* nearest = nullptr) const
  {
    const int i = grid_.cellX(xy.x()), j = grid_.cellY(xy.y());
    if (!grid_.inside(i, j))
      return std::numeric_limits<double>::infinity();
    const int k0 = index_[static_cast<std::size_t>(j) * grid_.nx() + i];
    if (k0 < 0)
      return std::numeric_limits<double>::infinity();
    const auto& samples = route_.samples();
    const int n = static_cast<int>(samples.size());
    double best = std::numeric_limits<double>::infinity();
    int best_k = k0;
    for (int dk = -24; dk <= 24; ++dk) {
      const int k = ((k0 + dk) % n + n) % n;
      const double d = (samples[k].xy - xy).norm();
      if (d < best) {
        best = d;
        best_k = k;
      }
    }
    if (nearest)
      *nearest = best_k;
    return best;
  }

private:
  const Route& route_;
  const Terrain& grid_;
  std::vector<float> dist_;
  std::vector<int> index_;
};

struct Bump
{
  Eigen::Vector2d xy;
  double height;
};

} // namespace

World
generateWorld(const WorldConfig& config, const Route& route, std::uint64_t seed)
{
  config.validate();
  const TerrainConfig& tc = config.terrain;
  const TreeConfig& trc = config.trees;
  const double cell = config.cell_size_m;

  // Extent: the route's bounding box plus the widest corridor and the margin.
  Eigen::Vector2d lo = route.samples().front().xy, hi = lo;
  double widest = 0.0;
  for (const auto& s : route.samples()) {
    lo = lo.cwiseMin(s.xy);
    hi = hi.cwiseMax(s.xy);
  }
  for (const auto& l : route.legs())
    widest = std::max(widest, l.corridor_half_width_m);
  lo -= Eigen::Vector2d::Constant(widest + config.margin_m);
  hi += Eigen::Vector2d::Constant(widest + config.margin_m);
  const int nx = static_cast<int>(std::ceil((hi.x() - lo.x()) / cell));
  const int ny = static_cast<int>(std::ceil((hi.y() - lo.y()) / cell));
  const Terrain grid = Terrain::flat(lo.x(), lo.y(), cell, nx, ny, 0.0);
  const RouteField field(route, grid, 5.0);

  // Rolling relief: six plane waves whose amplitude is proportional to their
  // wavelength (equal slope share), scaled so the steepest grid slope is the target.
  Rng trng(subSeed(seed, Stream::Terrain));
  struct Wave
  {
    Eigen::Vector2d k;
    double amp, phase;
  };
  std::vector<Wave> waves;
  for (int w = 0; w < 6; ++w) {
    const double lambda = trng.uniform(45.0, 220.0);
    const double dir = trng.uniform(0.0, 2.0 * M_PI);
    waves.push_back(
        {Eigen::Vector2d(std::cos(dir), std::sin(dir)) * (2 * M_PI / lambda),
         lambda / (2 * M_PI),
         trng.uniform(0.0, 2 * M_PI)});
  }
  auto rolling = [&](double x, double y) {
    double h = 0.0;
    for (const Wave& w : waves)
      h += w.amp * std::sin(w.k.x() * x + w.k.y() * y + w.phase);
    return h;
  };
  double max_grad = 1e-9;
  for (int j = 0; j <= ny; j += 2)
    for (int i = 0; i <= nx; i += 2) {
      const double x = lo.x() + i * cell, y = lo.y() + j * cell;
      double gx = 0.0, gy = 0.0;
      for (const Wave& w : waves) {
        const double c = w.amp * std::cos(w.k.x() * x + w.k.y() * y + w.phase);
        gx += c * w.k.x();
        gy += c * w.k.y();
      }
      max_grad = std::max(max_grad, std::hypot(gx, gy));
    }
  const double relief_scale = std::tan(tc.max_slope_deg * M_PI / 180.0) / max_grad;

  // Snow bumps on and beside the rough legs, bucketed for evaluation.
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
    if (trng.bernoulli(expected - count))
      ++count;
    const double h = samples[k].heading;
    const Eigen::Vector2d across(-std::sin(h), std::cos(h));
    for (int b = 0; b < count; ++b)
      bumps.push_back({samples[k].xy + trng.uniform(-band, band) * across,
                       trng.uniform(tc.bump_height_min_m, tc.bump_height_max_m)});
  }
  const double bucket = 4.0;
  const int bnx = static_cast<int>(std::ceil((hi.x() - lo.x()) / bucket)) + 1;
  const int bny = static_cast<int>(std::ceil((hi.y() - lo.y()) / bucket)) + 1;
  std::vector<std::vector<int>> buckets(static_cast<std::size_t>(bnx) * bny);
  for (std::size_t b = 0; b < bumps.size(); ++b) {
    const int bi
        = std::clamp(static_cast<int>((bumps[b].xy.x() - lo.x()) / bucket), 0, bnx - 1);
    const int bj
        = std::clamp(static_cast<int>((bumps[b].xy.y() - lo.y()) / bucket), 0, bny - 1);
    buckets[static_cast<std::size_t>(bj) * bnx + bi].push_back(static_cast<int>(b));
  }
  const double sigma = tc.bump_radius_m;
  const int reach = static_cast<int>(std::ceil(3.0 * sigma / bucket));
  auto bumpHeight = [&](double x, double y) {
    const int bi = static_cast<int>((x - lo.x()) / bucket);
    const int bj = static_cast<int>((y - lo.y()) / bucket);
    double h = 0.0;
    for (int j = std::max(0, bj - reach); j <= std::min(bny - 1, bj + reach); ++j)
      for (int i = std::max(0, bi - reach); i <= std::min(bnx - 1, bi + reach); ++i)
        for (int b : buckets[static_cast<std::size_t>(j) * bnx + i]) {
          const double d2 = (bumps[b].xy - Eigen::Vector2d(x, y)).squaredNorm();
          if (d2 < 9.0 * sigma * sigma)
            h += bumps[b].height * std::exp(-0.5 * d2 / (sigma * sigma));
        }
    return h;
  };
  Terrain terrain(lo.x(), lo.y(), cell, nx, ny, [&](double x, double y) {
    return relief_scale * rolling(x, y) + bumpHeight(x, y);
  });

  // Buildings beside the route near the start/end of the loop.
  Rng brng(subSeed(seed, Stream::Buildings));
  std::vector<OrientedBox> boxes;
  for (int b = 0; b < config.num_buildings; ++b) {
    const double along = brng.uniform(6.0, 22.0);
    const double s = (b % 2 == 0) ? along : route.length() - along;
    const RouteSample rs = route.at(s);
    const double side = (b / 2) % 2 == 0 ? 1.0 : -1.0;
    const Eigen::Vector2d across(-std::sin(rs.heading), std::cos(rs.heading));
    OrientedBox box;
    box.yaw = rs.heading + brng.uniform(-0.25, 0.25);
    box.half_extent
        = Eigen::Vector3d(brng.uniform(3.0, 6.0), brng.uniform(2.5, 4.5), 0.0);
    const double clearing = route.legs()[rs.leg].clearing_half_width_m;
    double offset = clearing + brng.uniform(3.0, 8.0) + box.half_extent.y();
    const double height = brng.uniform(3.0, 6.0);
    for (int attempt = 0; attempt < 40; ++attempt, offset += 1.0) {
      box.center.head<2>() = rs.xy + side * offset * across;
      bool clear = true;
      for (std::size_t k = 0; k < samples.size() && clear; k += 2) {
        const Eigen::Vector3d q(samples[k].xy.x(), samples[k].xy.y(), box.center.z());
        const double d = (samples[k].xy - box.center.head<2>()).norm();
        if (d < 30.0 && distance(q, box) < clearing + 1.0)
          clear = false;
      }
      box.half_extent.z() = 0.0;
      if (clear)
        break;
    }
    // Sink the base below the lowest snow under the footprint.
    double zlo = 1e300, zhi = -1e300;
    const double cy = std::cos(box.yaw), sy = std::sin(box.yaw);
    for (double u = -1.0; u <= 1.0; u += 0.25)
      for (double v = -1.0; v <= 1.0; v += 0.25) {
        const double lx = u * box.half_extent.x(), ly = v * box.half_extent.y();
        const double z = terrain.height(box.center.x() + cy * lx - sy * ly,
                                        box.center.y() + sy * lx + cy * ly);
        zlo = std::min(zlo, z);
        zhi = std::max(zhi, z);
      }
    const double base = zlo - 0.3, top = zhi + height;
    box.center.z() = 0.5 * (base + top);
    box.half_extent.z() = 0.5 * (top - base);
    boxes.push_back(box);
  }

  // Trees: one Bernoulli draw per cell at the density of the nearest leg.
  Rng rng(subSeed(seed, Stream::Trees));
  std::vector<VerticalCylinder> trunks;
  std::vector<Capsule> capsules;
  std::vector<Tree> trees;
  std::vector<int> cell_tree(static_cast<std::size_t>(nx) * ny, -1);
  const double cell_area_ha = cell * cell / 1e4;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const Eigen::Vector2d xy(lo.x() + (i + rng.uniform()) * cell,
                               lo.y() + (j + rng.uniform()) * cell);
      const double u_draw = rng.uniform();
      int nearest = 0;
      const double d = field.distance(xy, &nearest);
      if (!std::isfinite(d))
        continue;
      const RouteLeg& leg = route.legs()[samples[nearest].leg];
      if (d > leg.corridor_half_width_m || d < leg.clearing_half_width_m)
        continue;
      // Ramp the density up over the first metre beyond the clearing edge.
      const double ramp = std::min(1.0, d - leg.clearing_half_width_m);
      if (u_draw >= leg.stems_per_ha * cell_area_ha * ramp)
        continue;
      Tree t;
      t.position = xy;
      const double u = std::pow(rng.uniform(), 1.3);
      t.height = trc.height_min_m + (trc.height_max_m - trc.height_min_m) * u;
      t.trunk_radius = trc.trunk_radius_min_m
                       + (trc.trunk_radius_max_m - trc.trunk_radius_min_m)
                             * std::clamp(0.75 * u + 0.25 * rng.uniform(), 0.0, 1.0);
      const double crown_base = t.height * rng.uniform(0.08, 0.35);
      const double crown_r
          = std::min(trc.crown_radius_max_m,
                     t.height * trc.crown_radius_fraction * rng.uniform(0.8, 1.2));
      const double phase = rng.uniform(0.0, 2.0 * M_PI);
      // Keep trunks apart and out of buildings.
      bool ok = true;
      for (int dj = -1; dj <= 1 && ok; ++dj)
        for (int di = -1; di <= 1 && ok; ++di) {
          if (!grid.inside(i + di, j + dj))
            continue;
          const int o = cell_tree[static_cast<std::size_t>(j + dj) * nx + i + di];
          if (o >= 0
              && (trees[o].position - xy).norm()
                     < trees[o].trunk_radius + t.trunk_radius + 0.1)
            ok = false;
        }
      for (const OrientedBox& b : boxes)
        if (distance(Eigen::Vector3d(xy.x(), xy.y(), b.center.z()), b) < 1.5 + crown_r
            || (std::abs(xy.x() - b.center.x()) < b.half_extent.x() + b.half_extent.y()
                && std::abs(xy.y() - b.center.y())
                       < b.half_extent.x() + b.half_extent.y()))
          ok = false;
      if (!ok)
        continue;
      t.base_z = terrain.height(xy.x(), xy.y());
      cell_tree[static_cast<std::size_t>(j) * nx + i] = static_cast<int>(trees.size());
      trees.push_back(t);
      VerticalCylinder trunk;
      trunk.center = xy;
      trunk.radius = t.trunk_radius;
      trunk.z0 = t.base_z - 0.5;
      trunk.z1 = t.base_z + t.height;
      trunks.push_back(trunk);
      // Branch whorls: branch length shrinks linearly to the top (conical crown).
      const double droop = trc.droop_deg * M_PI / 180.0;
      const double clear_limit = 0.9 * leg.clearing_half_width_m;
      int w = 0;
      for (double z = crown_base; z < t.height - 0.3;
           z += trc.whorl_spacing_m * rng.uniform(0.8, 1.2), ++w) {
        const double length = crown_r * (t.height - z) / (t.height - crown_base) + 0.15;
        const int nb
            = std::max(1, trc.branches_per_whorl + (rng.bernoulli(0.5) ? 0 : -1));
        for (int b = 0; b < nb; ++b) {
          const double az
              = phase + w * 0.9 + 2.0 * M_PI * b / nb + rng.uniform(-0.3, 0.3);
          const double dr = droop * rng.uniform(0.6, 1.4);
          const Eigen::Vector3d dir(
              std::cos(az) * std::cos(dr), std::sin(az) * std::cos(dr), -std::sin(dr));
          Capsule cap;
          cap.a = Eigen::Vector3d(xy.x(), xy.y(), t.base_z + z)
                  + t.trunk_radius * Eigen::Vector3d(std::cos(az), std::sin(az), 0.0);
          double len = length * rng.uniform(0.75, 1.15);
          const double rad
              = trc.branch_radius_m * rng.uniform(0.7, 1.3)
                * (0.6 + 0.4 * std::min(1.0, len / std::max(0.3, crown_r)));
          for (int shrink = 0; shrink < 4; ++shrink) {
            cap.b = cap.a + len * dir;
            if (field.distance(cap.b.head<2>()) > clear_limit + rad)
              break;
            len *= 0.5;
          }
          if (field.distance(cap.b.head<2>()) <= clear_limit + rad)
            continue;
          cap.radius = rad;
          capsules.push_back(cap);
        }
      }
    }
  return World(std::move(terrain),
               std::move(trunks),
               std::move(capsules),
               std::move(boxes),
               std::move(trees));
}

} // namespace sim
} // namespace pcl_penalty_icp
