#include "world_generator_steps.h"

#include <pcl_penalty_icp/sim/world_generator.h>

#include <algorithm>
#include <cmath>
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

namespace detail {

GridExtent
gridExtent(const WorldConfig& config, const Route& route)
{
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
  const double cell = config.cell_size_m;
  const int nx = static_cast<int>(std::ceil((hi.x() - lo.x()) / cell));
  const int ny = static_cast<int>(std::ceil((hi.y() - lo.y()) / cell));
  return {lo, hi, cell, nx, ny};
}

} // namespace detail

World
generateWorld(const WorldConfig& config, const Route& route, std::uint64_t seed)
{
  using namespace detail;
  config.validate();
  const GridExtent extent = gridExtent(config, route);
  // A flat copy of the grid indexes the route field and the tree cells.
  const Terrain grid = Terrain::flat(
      extent.lo.x(), extent.lo.y(), extent.cell, extent.nx, extent.ny, 0.0);
  const RouteField field(route, grid, 5.0);

  Rng terrain_rng(subSeed(seed, Stream::Terrain));
  Terrain terrain = snowTerrain(config.terrain, route, extent, terrain_rng);

  Rng building_rng(subSeed(seed, Stream::Buildings));
  std::vector<OrientedBox> boxes
      = placeBuildings(config.num_buildings, route, terrain, building_rng);

  Rng tree_rng(subSeed(seed, Stream::Trees));
  Forest forest
      = growForest(config.trees, {route, grid, field, terrain, boxes}, tree_rng);

  return World(std::move(terrain),
               std::move(forest.trunks),
               std::move(forest.capsules),
               std::move(boxes),
               std::move(forest.trees));
}

} // namespace sim
} // namespace pcl_penalty_icp
