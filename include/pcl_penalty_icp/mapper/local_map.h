/**
 * \file local_map.h
 * \brief The map's spatial index (Babin et al., FSR 2019, section 3.3, step 3):
 *        epsilon insertion into a voxel hash, and the registration points (one
 * per `target_leaf` voxel, with their Gaussians) kept in tiles so that the cut
 *        map within r_max is gathered in time proportional to its own size.
 */
#pragma once

#include <pcl_penalty_icp/mapper/change_counts.h>
#include <pcl_penalty_icp/mapper/cut_map_tree.h>
#include <pcl_penalty_icp/mapper/gaussian_refresh.h>
#include <pcl_penalty_icp/mapper/map_array.h>
#include <pcl_penalty_icp/mapper/mapper_config.h>
#include <pcl_penalty_icp/mapper/target_point.h>
#include <pcl_penalty_icp/mapper/target_tiles.h>
#include <pcl_penalty_icp/mapper/voxel_hash_map.h>
#include <pcl_penalty_icp/target_gaussians.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief The map: every inserted point (float xyz, epsilon apart) and, per
 * tile, the registration points.
 *
 * Insertion (epsilon): a point is inserted only if no map point lies within
 * epsilon. The map points are chained per `target_leaf` voxel (the first point
 * of a voxel is its registration point), so the test walks the chains of the
 * one to eight voxels the epsilon ball touches; its cost does not depend on the
 * map size. Memory: 16 bytes per point (xyz + chain link); per registration
 * point (one per occupied target voxel) 32 bytes (TargetPoint + its index in
 * its tile) and an 8-byte hash slot at load 0.4-0.8; the tiles and the change
 * cells are small. */
class LocalMap
{
public:
  using Ptr = pcl::shared_ptr<LocalMap>;
  using ConstPtr = pcl::shared_ptr<const LocalMap>;

  /** \brief An empty map; `parallelism` for the epsilon test of an insertion and the
   * Gaussians. */
  LocalMap(const MapConfig& config, const Parallelism& parallelism);

  /** \brief Inserts the points (map frame) farther than epsilon from every map
   * point and from each other; non-finite points are skipped. Returns how many
   * went in. */
  std::size_t insert(const pcl::PointCloud<pcl::PointXYZ>& points_map);

  /** \brief True when a map point lies within `radius` (<= epsilon) of p. */
  bool hasPointWithin(const Eigen::Vector3f& p, float radius) const;

  /** \brief Registration points within `radius` of `centre` (radius <= 0: all),
   * read only from the tiles that intersect the ball. */
  void gatherTarget(const Eigen::Vector3d& centre,
                    double radius,
                    pcl::PointCloud<pcl::PointXYZ>& cloud,
                    std::vector<TargetRef>& refs) const;

  TargetPoint&
  target(TargetRef ref)
  {
    return targets_[ref];
  }
  const TargetPoint&
  target(TargetRef ref) const
  {
    return targets_[ref];
  }

  /** \brief The registration points the last insert() created, in order. */
  const std::vector<TargetRef>&
  newTargets() const
  {
    return new_targets_;
  }
  /** \brief The position of registration point `ref`. */
  const Eigen::Vector3f&
  targetPosition(TargetRef ref) const
  {
    return xyz_[targets_[ref].point()];
  }
  const TargetTiles&
  tiles() const
  {
    return tiles_;
  }

  std::size_t
  size() const
  {
    return xyz_.size();
  }
  std::size_t
  targetSize() const
  {
    return targets_.size();
  }
  /** \brief Bytes allocated by the map (points, hashes, tiles, target points).
   */
  std::size_t memoryBytes() const;

  /** \brief Every map point. */
  pcl::PointCloud<pcl::PointXYZ>::Ptr points() const;
  /** \brief Every map point with the normal (n1) and curvature of its voxel's
   * registration point. The Gaussians the refresh policy would compute on the
   * whole map are computed for this output only (on a copy of the registration
   * points), so reading the map leaves the mapping that follows unchanged. */
  pcl::PointCloud<pcl::PointNormal>::Ptr pointsWithNormals() const;

  /** \brief Refreshes the Gaussians of target points `refs` (positions `cloud`,
   * kd-tree `tree` on it, gathered within `radius` of `centre`, radius <= 0:
   * the whole map) as GaussianRefresh decides; fills `out` (one per ref). */
  void updateGaussians(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                       const CutMapTree& tree,
                       const std::vector<TargetRef>& refs,
                       const Eigen::Vector3d& centre,
                       double radius,
                       PointGaussians& out);

  const GaussianEstimationParams&
  gaussianParams() const
  {
    return refresh_.params();
  }

private:
  struct VoxelLookups;
  std::uint64_t targetKey(const Eigen::Vector3f& p) const;
  /// The voxel key of target point t (the voxel of its first map point).
  std::uint64_t keyOfTarget(std::uint32_t t) const;
  /// The target point of voxel `key` (VoxelHashMap::kNone: none), through `cache`
  /// when given.
  std::uint32_t findTarget(std::uint64_t key, VoxelLookups* cache) const;
  /// True when a map point with an id >= `first` lies within `radius` of p. Chains
  /// run newest first, so a walk stops at the first older point.
  bool hasPointWithin(const Eigen::Vector3f& p,
                      float radius,
                      std::uint32_t first,
                      VoxelLookups* cache) const;

  double epsilon_;
  double target_leaf_;
  Parallelism parallelism_;
  GaussianRefresh refresh_;
  // The map-sized arrays grow by blocks (map_array.h) and the voxel table by shards
  // (ShardedVoxelHashMap): no insert copies or rehashes the whole map.
  MapArray<Eigen::Vector3f> xyz_;     ///< every map point
  MapArray<std::uint32_t> next_;      ///< chain of points in the same target voxel
  ShardedVoxelHashMap target_voxels_; ///< target voxel -> its target point
  MapArray<TargetPoint> targets_;
  std::vector<TargetRef> new_targets_; ///< created by the last insert()
  TargetTiles tiles_;
  /// Registration points added per change cell (twice the Gaussian radius).
  ChangeCounts changes_;
};

} // namespace mapper
} // namespace pcl_penalty_icp
