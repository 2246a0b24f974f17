#include "world_generator_steps.h"

#include <algorithm>
#include <cmath>

namespace pcl_penalty_icp {
namespace sim {
namespace detail {

namespace {

/// A drawn tree before it is placed: its record plus the crown parameters.
struct TreeShape
{
  Tree tree;
  double crown_base; ///< height of the lowest whorl above the base
  double crown_radius;
  double phase; ///< azimuth of the first branch
};

/// Walks the grid once, cell by cell; every random draw happens in that order, so the
/// forest is the same for the same seed.
class ForestGrower
{
public:
  ForestGrower(const TreeConfig& config, const ForestSite& site, Rng& rng)
  : config_(config)
  , route_(site.route)
  , grid_(site.grid)
  , field_(site.field)
  , terrain_(site.terrain)
  , boxes_(site.boxes)
  , rng_(rng)
  , cell_tree_(static_cast<std::size_t>(site.grid.nx()) * site.grid.ny(), -1)
  {}

  Forest
  grow()
  {
    for (int j = 0; j < grid_.ny(); ++j)
      for (int i = 0; i < grid_.nx(); ++i)
        tryCell(i, j);
    return std::move(forest_);
  }

private:
  void tryCell(int i, int j);
  TreeShape drawShape(const Eigen::Vector2d& xy);
  bool standsFree(int i, int j, const TreeShape& shape) const;
  void addBranchWhorls(const TreeShape& shape, double clearing_half_width);
  void addBranch(const TreeShape& shape,
                 double z,
                 int whorl,
                 double angle,
                 double length,
                 double clear_limit);

  const TreeConfig& config_;
  const Route& route_;
  const Terrain& grid_;
  const RouteField& field_;
  const Terrain& terrain_;
  const std::vector<OrientedBox>& boxes_;
  Rng& rng_;
  std::vector<int> cell_tree_; ///< index of the tree rooted in each cell, or -1
  Forest forest_;
};

/// One Bernoulli draw per cell at the density of the nearest leg.
void
ForestGrower::tryCell(int i, int j)
{
  const double cell = grid_.cellSize();
  // y drawn before x, in sequence (argument order is unspecified).
  const double v = rng_.uniform();
  const double u = rng_.uniform();
  const Eigen::Vector2d xy(grid_.x0() + (i + u) * cell, grid_.y0() + (j + v) * cell);
  const double u_draw = rng_.uniform();
  int nearest = 0;
  const double d = field_.distance(xy, &nearest);
  if (!std::isfinite(d))
    return;
  const RouteLeg& leg = route_.legs()[route_.samples()[nearest].leg];
  if (d > leg.corridor_half_width_m || d < leg.clearing_half_width_m)
    return;
  // Ramp the density up over the first metre beyond the clearing edge.
  const double ramp = std::min(1.0, d - leg.clearing_half_width_m);
  const double cell_area_ha = cell * cell / 1e4;
  if (u_draw >= leg.stems_per_ha * cell_area_ha * ramp)
    return;
  TreeShape shape = drawShape(xy);
  if (!standsFree(i, j, shape))
    return;
  Tree& t = shape.tree;
  t.base_z = terrain_.height(xy.x(), xy.y());
  cell_tree_[static_cast<std::size_t>(j) * grid_.nx() + i]
      = static_cast<int>(forest_.trees.size());
  forest_.trees.push_back(t);
  VerticalCylinder trunk;
  trunk.center = xy;
  trunk.radius = t.trunk_radius;
  trunk.z0 = t.base_z - 0.5;
  trunk.z1 = t.base_z + t.height;
  forest_.trunks.push_back(trunk);
  addBranchWhorls(shape, leg.clearing_half_width_m);
}

/// Height skewed towards short trees; the trunk radius grows with the height.
TreeShape
ForestGrower::drawShape(const Eigen::Vector2d& xy)
{
  const TreeConfig& trc = config_;
  TreeShape s;
  Tree& t = s.tree;
  t.position = xy;
  const double u = std::pow(rng_.uniform(), 1.3);
  t.height = trc.height_min_m + (trc.height_max_m - trc.height_min_m) * u;
  t.trunk_radius = trc.trunk_radius_min_m
                   + (trc.trunk_radius_max_m - trc.trunk_radius_min_m)
                         * std::clamp(0.75 * u + 0.25 * rng_.uniform(), 0.0, 1.0);
  s.crown_base = t.height * rng_.uniform(0.08, 0.35);
  s.crown_radius
      = std::min(trc.crown_radius_max_m,
                 t.height * trc.crown_radius_fraction * rng_.uniform(0.8, 1.2));
  s.phase = rng_.uniform(0.0, 2.0 * M_PI);
  return s;
}

/// Keeps trunks apart (neighbouring cells) and trees out of and away from buildings.
bool
ForestGrower::standsFree(int i, int j, const TreeShape& shape) const
{
  const Tree& t = shape.tree;
  const Eigen::Vector2d& xy = t.position;
  for (int dj = -1; dj <= 1; ++dj)
    for (int di = -1; di <= 1; ++di) {
      if (!grid_.inside(i + di, j + dj))
        continue;
      const int o = cell_tree_[static_cast<std::size_t>(j + dj) * grid_.nx() + i + di];
      if (o >= 0
          && (forest_.trees[o].position - xy).norm()
                 < forest_.trees[o].trunk_radius + t.trunk_radius + 0.1)
        return false;
    }
  for (const OrientedBox& b : boxes_)
    if (distance(Eigen::Vector3d(xy.x(), xy.y(), b.center.z()), b)
            < 1.5 + shape.crown_radius
        || (std::abs(xy.x() - b.center.x()) < b.half_extent.x() + b.half_extent.y()
            && std::abs(xy.y() - b.center.y()) < b.half_extent.x() + b.half_extent.y()))
      return false;
  return true;
}

/// Branch whorls up the crown; branch length shrinks linearly to the top (conical
/// crown).
void
ForestGrower::addBranchWhorls(const TreeShape& shape, double clearing_half_width)
{
  const TreeConfig& trc = config_;
  const Tree& t = shape.tree;
  const double clear_limit = 0.9 * clearing_half_width;
  int w = 0;
  for (double z = shape.crown_base; z < t.height - 0.3;
       z += trc.whorl_spacing_m * rng_.uniform(0.8, 1.2), ++w) {
    const double length
        = shape.crown_radius * (t.height - z) / (t.height - shape.crown_base) + 0.15;
    const int nb = std::max(1, trc.branches_per_whorl + (rng_.bernoulli(0.5) ? 0 : -1));
    for (int b = 0; b < nb; ++b)
      addBranch(shape, z, w, 2.0 * M_PI * b / nb, length, clear_limit);
  }
}

/// One branch at azimuth `angle` within whorl `whorl`; halved (up to four times)
/// until its tip stays out of the clearing, dropped if it still reaches in.
void
ForestGrower::addBranch(const TreeShape& shape,
                        double z,
                        int whorl,
                        double angle,
                        double length,
                        double clear_limit)
{
  const TreeConfig& trc = config_;
  const Tree& t = shape.tree;
  const double droop = trc.droop_deg * M_PI / 180.0;
  const double az = shape.phase + whorl * 0.9 + angle + rng_.uniform(-0.3, 0.3);
  const double dr = droop * rng_.uniform(0.6, 1.4);
  const Eigen::Vector3d dir(
      std::cos(az) * std::cos(dr), std::sin(az) * std::cos(dr), -std::sin(dr));
  Capsule cap;
  cap.a = Eigen::Vector3d(t.position.x(), t.position.y(), t.base_z + z)
          + t.trunk_radius * Eigen::Vector3d(std::cos(az), std::sin(az), 0.0);
  double len = length * rng_.uniform(0.75, 1.15);
  const double rad
      = trc.branch_radius_m * rng_.uniform(0.7, 1.3)
        * (0.6 + 0.4 * std::min(1.0, len / std::max(0.3, shape.crown_radius)));
  for (int shrink = 0; shrink < 4; ++shrink) {
    cap.b = cap.a + len * dir;
    if (field_.distance(cap.b.head<2>()) > clear_limit + rad)
      break;
    len *= 0.5;
  }
  if (field_.distance(cap.b.head<2>()) <= clear_limit + rad)
    return;
  cap.radius = rad;
  forest_.capsules.push_back(cap);
}

} // namespace

Forest
growForest(const TreeConfig& config, const ForestSite& site, Rng& rng)
{
  return ForestGrower(config, site, rng).grow();
}

} // namespace detail
} // namespace sim
} // namespace pcl_penalty_icp
