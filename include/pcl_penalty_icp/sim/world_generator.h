/**
 * \file world_generator.h
 * \brief Procedural boreal forest along a route: rolling snow terrain with a rough
 *        stretch, conifers (trunk + branch whorls) at the density of each leg, and a
 *        couple of box buildings at the start/end of the loop.
 */
#pragma once

#include <pcl_penalty_icp/sim/route.h>
#include <pcl_penalty_icp/sim/world.h>

#include <cstdint>

namespace pcl_penalty_icp {
namespace sim {

/** \brief Terrain shape. */
struct TerrainConfig
{
  double max_slope_deg = 15.0; ///< steepest slope of the rolling relief
  double bump_height_min_m = 0.3;
  double bump_height_max_m = 0.5;
  double bump_radius_m = 1.2;   ///< Gaussian sigma of a bump
  double bumps_per_100m2 = 3.0; ///< at roughness 1 (route legs scale it)
};

/** \brief Conifer shape (boreal spruce / fir). */
struct TreeConfig
{
  double height_min_m = 5.0;
  double height_max_m = 18.0;
  double trunk_radius_min_m = 0.05;
  double trunk_radius_max_m = 0.25;
  double crown_radius_fraction = 0.17; ///< crown base radius / tree height
  double crown_radius_max_m = 2.8;
  double whorl_spacing_m = 0.7;
  int branches_per_whorl = 5;
  double branch_radius_m = 0.045; ///< branch + foliage sleeve radius
  double droop_deg = 15.0;
};

/** \brief Everything the world generator needs besides the route. */
struct WorldConfig
{
  double cell_size_m = 1.0; ///< terrain resolution = ray-casting grid cell
  double margin_m = 25.0;   ///< terrain beyond the widest corridor
  int num_buildings = 2;    ///< boxes near the start/end of the loop
  TerrainConfig terrain;
  TreeConfig trees;

  /** \brief Throws std::invalid_argument with a clear message on a bad value. */
  void validate() const;
};

/** \brief Builds the world for `route`; the same (config, route, seed) gives the same
 * world, bit for bit. */
World generateWorld(const WorldConfig& config, const Route& route, std::uint64_t seed);

} // namespace sim
} // namespace pcl_penalty_icp
