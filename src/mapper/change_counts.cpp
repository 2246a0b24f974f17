#include "reserve_gently.h"

#include <pcl_penalty_icp/mapper/change_counts.h>

namespace pcl_penalty_icp {
namespace mapper {

ChangeCounts::ChangeCounts(double cell_size)
: cell_size_(cell_size)
{}

void
ChangeCounts::add(const Eigen::Vector3f& p)
{
  const Eigen::Vector3i c = voxelCell(p, cell_size_);
  const std::uint64_t key = voxelKey(c);
  const auto key_of = [this](std::uint32_t i) { return voxelKey(cells_[i].coord); };
  const std::uint32_t i = index_.find(key, key_of);
  if (i != VoxelHashMap::kNone) {
    ++cells_[i].count;
    return;
  }
  detail::reserveGently(cells_, 1);
  cells_.push_back({c, 1u});
  index_.set(key, static_cast<std::uint32_t>(cells_.size() - 1), key_of);
}

std::uint32_t
ChangeCounts::around(const Eigen::Vector3f& p) const
{
  // The ball touches at most two cells per axis, the point's own and the neighbour on
  // the side of the nearer face.
  const Eigen::Vector3i c = voxelCell(p, cell_size_);
  Eigen::Vector3i lo = c;
  for (int a = 0; a < 3; ++a)
    if (p[a] / cell_size_ - c[a] < 0.5)
      --lo[a];
  const auto key_of = [this](std::uint32_t i) { return voxelKey(cells_[i].coord); };
  std::uint32_t sum = 0;
  for (int dx = 0; dx <= 1; ++dx)
    for (int dy = 0; dy <= 1; ++dy)
      for (int dz = 0; dz <= 1; ++dz) {
        const std::uint32_t i
            = index_.find(voxelKey(lo.x() + dx, lo.y() + dy, lo.z() + dz), key_of);
        if (i != VoxelHashMap::kNone)
          sum += cells_[i].count;
      }
  return sum;
}

std::size_t
ChangeCounts::memoryBytes() const
{
  return cells_.capacity() * sizeof(Cell) + index_.memoryBytes();
}

} // namespace mapper
} // namespace pcl_penalty_icp
