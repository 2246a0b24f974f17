#include "reserve_gently.h"

#include <pcl_penalty_icp/mapper/target_tiles.h>

#include <utility>

namespace pcl_penalty_icp {
namespace mapper {

TargetTiles::TargetTiles(double tile_size)
: tile_size_(tile_size)
{}

std::uint32_t
TargetTiles::tileFor(const Eigen::Vector3f& p)
{
  const Eigen::Vector3i c = voxelCell(p, tile_size_);
  const std::uint64_t key = voxelKey(c);
  const auto key_of = [this](std::uint32_t t) { return voxelKey(tiles_[t].coord); };
  std::uint32_t t = index_.find(key, key_of);
  if (t != VoxelHashMap::kNone)
    return t;
  t = static_cast<std::uint32_t>(tiles_.size());
  tiles_.push_back(Tile{{}, c});
  index_.set(key, t, key_of);
  if (tiles_.size() == 1) {
    min_ = max_ = c;
  } else {
    min_ = min_.cwiseMin(c);
    max_ = max_.cwiseMax(c);
  }
  return t;
}

void
TargetTiles::add(TargetRef ref, const Eigen::Vector3f& p)
{
  auto& tile = tiles_[tileFor(p)].targets;
  detail::reserveGently(tile, 1);
  tile.push_back(ref);
}

void
TargetTiles::gather(const Eigen::Vector3d& centre,
                    double radius,
                    const MapArray<Eigen::Vector3f>& xyz,
                    const MapArray<TargetPoint>& targets,
                    pcl::PointCloud<pcl::PointXYZ>& cloud,
                    std::vector<TargetRef>& refs) const
{
  cloud.clear();
  refs.clear();
  if (tiles_.empty())
    return;
  Eigen::Vector3i lo = min_, hi = max_;
  if (radius > 0.0) {
    const Eigen::Vector3f c = centre.cast<float>();
    lo = lo.cwiseMax(voxelCell(c - Eigen::Vector3f::Constant(radius), tile_size_));
    hi = hi.cwiseMin(voxelCell(c + Eigen::Vector3f::Constant(radius), tile_size_));
  }
  const double r2 = radius * radius;
  const auto key_of = [this](std::uint32_t t) { return voxelKey(tiles_[t].coord); };
  // Pass 1: the tiles that intersect the ball (and whether wholly inside), so that
  // the output is allocated once.
  std::vector<std::pair<std::uint32_t, bool>> picked;
  std::size_t count = 0;
  for (int ix = lo.x(); ix <= hi.x(); ++ix)
    for (int iy = lo.y(); iy <= hi.y(); ++iy)
      for (int iz = lo.z(); iz <= hi.z(); ++iz) {
        const std::uint32_t t = index_.find(voxelKey(ix, iy, iz), key_of);
        if (t == VoxelHashMap::kNone)
          continue;
        bool inside = radius <= 0.0;
        if (radius > 0.0) {
          // Distance from the centre to the tile's box, and to its farthest corner.
          const Eigen::Vector3d bmin = Eigen::Vector3d(ix, iy, iz) * tile_size_;
          const Eigen::Vector3d bmax = bmin + Eigen::Vector3d::Constant(tile_size_);
          const Eigen::Vector3d d = (bmin - centre)
                                        .cwiseMax(centre - bmax)
                                        .cwiseMax(Eigen::Vector3d::Zero());
          if (d.squaredNorm() > r2)
            continue;
          const Eigen::Vector3d f
              = (bmin - centre).cwiseAbs().cwiseMax((bmax - centre).cwiseAbs());
          inside = f.squaredNorm() <= r2;
        }
        picked.emplace_back(t, inside);
        count += tiles_[t].targets.size();
      }
  // Pass 2: the points.
  cloud.reserve(count);
  refs.reserve(count);
  for (const auto& [t, inside] : picked)
    for (const TargetRef id : tiles_[t].targets) {
      const Eigen::Vector3f& p = xyz[targets[id].point()];
      if (!inside && (p.cast<double>() - centre).squaredNorm() > r2)
        continue;
      pcl::PointXYZ q;
      q.getVector3fMap() = p;
      cloud.push_back(q);
      refs.push_back(id);
    }
}

std::uint32_t
TargetTiles::tileAt(const Eigen::Vector3f& p) const
{
  const auto key_of = [this](std::uint32_t t) { return voxelKey(tiles_[t].coord); };
  return index_.find(voxelKey(voxelCell(p, tile_size_)), key_of);
}

double
TargetTiles::distanceTo(std::uint32_t t, const Eigen::Vector3d& centre) const
{
  const Eigen::Vector3d bmin = tiles_[t].coord.cast<double>() * tile_size_;
  const Eigen::Vector3d bmax = bmin + Eigen::Vector3d::Constant(tile_size_);
  return (bmin - centre)
      .cwiseMax(centre - bmax)
      .cwiseMax(Eigen::Vector3d::Zero())
      .norm();
}

std::size_t
TargetTiles::memoryBytes() const
{
  std::size_t b = index_.memoryBytes() + tiles_.capacity() * sizeof(Tile);
  for (const auto& t : tiles_)
    b += t.targets.capacity() * sizeof(TargetRef);
  return b;
}

} // namespace mapper
} // namespace pcl_penalty_icp
