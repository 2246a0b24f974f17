/**
 * \file target_tiles.h
 * \brief The map's registration points grouped in cubic tiles, so that the cut map
 *        within r_max (Babin et al., FSR 2019, section 3.3) is gathered in time
 *        proportional to its own size, not to the map's.
 */
#pragma once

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
              const std::vector<Eigen::Vector3f>& xyz,
              const std::vector<TargetPoint>& targets,
              pcl::PointCloud<pcl::PointXYZ>& cloud,
              std::vector<TargetRef>& refs) const;

  std::size_t memoryBytes() const;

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
