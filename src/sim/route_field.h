/**
 * \file route_field.h
 * \brief Distance to the route, looked up per grid cell: the world generator asks it
 *        for every candidate tree and branch tip, so a scan of all route samples
 *        per query would dominate the generation time.
 */
#pragma once

#include <pcl_penalty_icp/sim/route.h>
#include <pcl_penalty_icp/sim/terrain.h>

#include <Eigen/Core>

#include <vector>

namespace pcl_penalty_icp {
namespace sim {
namespace detail {

/// Nearest route sample per grid cell (stamped within each leg's corridor).
class RouteField
{
public:
  /// Stamps every fourth route sample into the cells within its leg's corridor
  /// half-width plus `margin`; `route` and `grid` must outlive the field.
  RouteField(const Route& route, const Terrain& grid, double margin);

  /// Distance from xy to the route and the nearest sample (refined around the cell's);
  /// infinity outside the stamped cells.
  double distance(const Eigen::Vector2d& xy, int* nearest = nullptr) const;

private:
  const Route& route_;
  const Terrain& grid_;
  std::vector<float> dist_;
  std::vector<int> index_;
};

} // namespace detail
} // namespace sim
} // namespace pcl_penalty_icp
