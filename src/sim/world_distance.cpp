#include <pcl_penalty_icp/sim/world.h>

#include <algorithm>
#include <limits>

namespace pcl_penalty_icp {
namespace sim {

double
World::distanceRef(std::uint32_t ref, const Eigen::Vector3d& p) const
{
  const std::uint32_t type = ref >> kTypeShift;
  const std::uint32_t k = ref & ((1u << kTypeShift) - 1);
  if (type == kTrunk)
    return distance(p, trunks_[k]);
  if (type == kCapsule)
    return distance(p, capsules_[k]);
  return distance(p, boxes_[k]);
}

double
World::distanceToSurface(const Eigen::Vector3d& p) const
{
  const int nx = terrain_.nx(), ny = terrain_.ny();
  const int ci = std::clamp(terrain_.cellX(p.x()), 0, nx - 1);
  const int cj = std::clamp(terrain_.cellY(p.y()), 0, ny - 1);
  const double c = terrain_.cellSize();
  double best = std::numeric_limits<double>::infinity();
  const int max_ring = std::max(nx, ny);
  auto visit = [&](int i, int j) {
    if (i < 0 || j < 0 || i >= nx || j >= ny)
      return;
    best = std::min(best, terrain_.distanceToCell(p, i, j));
    const std::size_t k = cellIndex(i, j);
    for (std::uint32_t r = cell_offset_[k]; r < cell_offset_[k + 1]; ++r)
      best = std::min(best, distanceRef(cell_refs_[r], p));
  };
  for (int ring = 0; ring <= max_ring; ++ring) {
    if (ring == 0)
      visit(ci, cj);
    else
      for (int t = -ring; t <= ring; ++t) {
        visit(ci + t, cj - ring);
        visit(ci + t, cj + ring);
        if (t != -ring && t != ring) {
          visit(ci - ring, cj + t);
          visit(ci + ring, cj + t);
        }
      }
    // Everything not yet visited lies at least ring * c away in x or y.
    if (best <= ring * c)
      break;
  }
  return best;
}

} // namespace sim
} // namespace pcl_penalty_icp
