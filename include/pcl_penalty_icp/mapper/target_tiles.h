/**
 * \file target_tiles.h
 * \brief The map's registration points grouped in cubic tiles, so that the cut map
 *        within r_max (Babin et al., FSR 2019, section 3.3) is gathered in time
 *        proportional to its own size, not to the map's.
 */
#pragma once

#include <pcl_penalty_icp/mapper/map_array.h>
#include <pcl_penalty_icp/mapper/target_point.h>
#include <pcl_penalty_icp/mapper/voxel_hash_map.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include <vector>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief Registration points per tile of edge `tile_size`, with the bounding box of
 * the occupied tiles. */
class TargetTiles
{
public:
  explicit TargetTiles(double tile_size);

  /** \brief Files registration point `ref` (at p) in its tile. */
  void add(TargetRef ref, const Eigen::Vector3f& p);

  /** \brief The registration points within `radius` of `centre` (radius <= 0: all),
   * read only from the tiles that intersect the ball; `xyz` and `targets` give their
   * positions (LocalMap's map points and target points). */
  void gather(const Eigen::Vector3d& centre,
              double radius,
              const MapArray<Eigen::Vector3f>& xyz,
              const MapArray<TargetPoint>& targets,
              pcl::PointCloud<pcl::PointXYZ>& cloud,
              std::vector<TargetRef>& refs) const;

  std::size_t memoryBytes() const;

  /** \brief Tiles so far; a tile's index never changes. */
  std::size_t
  tileCount() const
  {
    return tiles_.size();
  }
  double
  tileSize() const
  {
    return tile_size_;
  }
  /** \brief The index of the tile holding p, or VoxelHashMap::kNone. */
  std::uint32_t tileAt(const Eigen::Vector3f& p) const;
  /** \brief The registration points of tile `t`, in the order they were filed. */
  const std::vector<TargetRef>&
  targetsOf(std::uint32_t t) const
  {
    return tiles_[t].targets;
  }
  /** \brief Distance from `centre` to the box of tile `t`. */
  double distanceTo(std::uint32_t t, const Eigen::Vector3d& centre) const;
  /** \brief Calls f(tile index) for every tile whose box lies within `radius` of
   * `centre` (radius <= 0: every tile), in a fixed order. */
  template <typename F>
  void
  forEachTileWithin(const Eigen::Vector3d& centre, double radius, const F& f) const
  {
    if (radius <= 0.0) {
      for (std::uint32_t t = 0; t < tiles_.size(); ++t)
        f(t);
      return;
    }
    const Eigen::Vector3f c = centre.cast<float>();
    const Eigen::Vector3f r = Eigen::Vector3f::Constant(static_cast<float>(radius));
    const Eigen::Vector3i lo = min_.cwiseMax(voxelCell(c - r, tile_size_));
    const Eigen::Vector3i hi = max_.cwiseMin(voxelCell(c + r, tile_size_));
    const auto key_of = [this](std::uint32_t t) { return voxelKey(tiles_[t].coord); };
    for (int ix = lo.x(); ix <= hi.x(); ++ix)
      for (int iy = lo.y(); iy <= hi.y(); ++iy)
        for (int iz = lo.z(); iz <= hi.z(); ++iz) {
          const std::uint32_t t = index_.find(voxelKey(ix, iy, iz), key_of);
          if (t != VoxelHashMap::kNone && distanceTo(t, centre) <= radius)
            f(t);
        }
  }

private:
  struct Tile
  {
    std::vector<TargetRef> targets;
    Eigen::Vector3i coord;
  };
  /** \brief The tile holding p (created when new). */
  std::uint32_t tileFor(const Eigen::Vector3f& p);

  double tile_size_;
  VoxelHashMap index_; ///< tile coordinate -> index in tiles_
  std::vector<Tile> tiles_;
  Eigen::Vector3i min_ = Eigen::Vector3i::Constant(0);
  Eigen::Vector3i max_ = Eigen::Vector3i::Constant(-1);
};

} // namespace mapper
} // namespace pcl_penalty_icp
