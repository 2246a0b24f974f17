/**
 * \file world_generator_steps.h
 * \brief The steps generateWorld runs, in order: grid extent, snow terrain,
 *        buildings, forest. Each step draws from its own random stream, so the world
 *        depends only on (config, route, seed).
 */
#pragma once

#include "route_field.h"

#include <pcl_penalty_icp/sim/random.h>
#include <pcl_penalty_icp/sim/world.h>
#include <pcl_penalty_icp/sim/world_generator.h>

#include <Eigen/Core>

#include <vector>

namespace pcl_penalty_icp {
namespace sim {
namespace detail {

/// The terrain grid: origin `lo`, `nx` x `ny` cells of `cell` metres covering `hi`.
struct GridExtent
{
  Eigen::Vector2d lo, hi;
  double cell;
  int nx, ny;
};

/// The route's bounding box grown by the widest corridor and the margin.
GridExtent gridExtent(const WorldConfig& config, const Route& route);

/// Rolling relief scaled to the configured steepest slope, plus snow bumps on and
/// beside the rough legs.
Terrain snowTerrain(const TerrainConfig& config,
                    const Route& route,
                    const GridExtent& extent,
                    Rng& rng);

/// `count` boxes beside the route, alternating between the start and the end of the
/// loop, pushed clear of the clearing and sunk into the snow.
std::vector<OrientedBox>
placeBuildings(int count, const Route& route, const Terrain& terrain, Rng& rng);

/// Trunks, branch capsules and the tree records of the forest.
struct Forest
{
  std::vector<VerticalCylinder> trunks;
  std::vector<Capsule> capsules;
  std::vector<Tree> trees;
};

/// What the forest grows around: the route, the flat grid of candidate cells with its
/// route field, the snow and the buildings to keep clear of.
struct ForestSite
{
  const Route& route;
  const Terrain& grid;
  const RouteField& field;
  const Terrain& terrain;
  const std::vector<OrientedBox>& boxes;
};

/// Trees at the density of each leg: one candidate per cell of the site's grid, kept
/// out of the clearing, away from other trunks and from the buildings.
Forest growForest(const TreeConfig& config, const ForestSite& site, Rng& rng);

} // namespace detail
} // namespace sim
} // namespace pcl_penalty_icp
