#include "route_field.h"

#include <cmath>
#include <limits>

namespace pcl_penalty_icp {
namespace sim {
namespace detail {

RouteField::RouteField(const Route& route, const Terrain& grid, double margin)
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

double
RouteField::distance(const Eigen::Vector2d& xy, int* nearest) const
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
  // The cell's sample is the nearest to the cell centre, not to xy: search the 24
  // samples either side of it (6 m of route at the default step).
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

} // namespace detail
} // namespace sim
} // namespace pcl_penalty_icp
