/**
 * \file local_map.h
 * \brief The map's spatial index (Babin et al., FSR 2019, section 3.3, step 3):
 *        epsilon insertion into a voxel hash, and the registration points (one per
 *        `target_leaf` voxel, with their Gaussians) kept in tiles so that the cut
 *        map within r_max is gathered in time proportional to its own size.
 */
#pragma once

#include <pcl_penalty_icp/mapper/mapper_config.h>
#include <pcl_penalty_icp/target_gaussians.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <vector>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief Open-addressing hash map from 64-bit voxel keys to 32-bit values (linear
 * probing, grows at load 0.7): 12 bytes per slot instead of a node per entry. */
class VoxelHashMap
{
public:
  static constexpr std::uint32_t kNone = 0xffffffffu;
  /** \brief The value stored for `key`, or kNone. */
  std::uint32_t find(std::uint64_t key) const;
  /** \brief Sets key -> value (inserting or overwriting). */
  void set(std::uint64_t key, std::uint32_t value);
  std::size_t
  size() const
  {
    return size_;
  }
  std::size_t
  memoryBytes() const
  {
    return keys_.capacity() * sizeof(std::uint64_t)
           + values_.capacity() * sizeof(std::uint32_t);
  }

private:
  void grow();
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> values_;
  std::size_t size_ = 0;
  std::uint64_t mask_ = 0;
};

/** \brief Packs integer voxel coordinates (21 bits each, signed) into one key. */
std::uint64_t voxelKey(std::int64_t ix, std::int64_t iy, std::int64_t iz);

/** \brief One registration point of the map: position and its Gaussian (computed
 * once from the map around it, the first time it is part of a cut map with a full
 * neighbourhood). */
struct TargetPoint
{
  float x = 0.f, y = 0.f, z = 0.f;
  bool gaussian_final = false;
  PointGaussian gaussian;
};

/** \brief Where a target point lives (tile, index in it). */
struct TargetRef
{
  std::uint32_t tile = 0;
  std::uint32_t index = 0;
};

/** \brief The map: every inserted point (float xyz, epsilon apart) and, per tile, the
 * registration points.
 *
 * Insertion (epsilon): a point is inserted only if no map point lies within epsilon;
 * the test looks up the 27 voxels of size epsilon around it in the hash, so its cost
 * does not depend on the map size. A point that is the first in its `target_leaf`
 * voxel also becomes a registration point of its tile.
 * Memory: 16 bytes per point (xyz + chain link), the hash slots (12 bytes / load),
 * and the registration points (one per target voxel). */
class LocalMap
{
public:
  explicit LocalMap(const MapperConfig& config);

  /** \brief Inserts the points (map frame) farther than epsilon from every map point
   * and from each other; non-finite points are skipped. Returns how many went in. */
  std::size_t insert(const pcl::PointCloud<pcl::PointXYZ>& points_map);

  /** \brief True when a map point lies within `radius` (<= epsilon) of p. */
  bool hasPointWithin(const Eigen::Vector3f& p, float radius) const;

  /** \brief Registration points within `radius` of `centre` (radius <= 0: all), read
   * only from the tiles that intersect the ball. */
  void gatherTarget(const Eigen::Vector3d& centre,
                    double radius,
                    pcl::PointCloud<pcl::PointXYZ>& cloud,
                    std::vector<TargetRef>& refs) const;

  TargetPoint&
  target(const TargetRef& ref)
  {
    return tiles_[ref.tile].points[ref.index];
  }
  const TargetPoint&
  target(const TargetRef& ref) const
  {
    return tiles_[ref.tile].points[ref.index];
  }

  std::size_t
  size() const
  {
    return xyz_.size();
  }
  std::size_t
  targetSize() const
  {
    return num_targets_;
  }
  /** \brief Bytes allocated by the map (points, hashes, tiles, target points). */
  std::size_t memoryBytes() const;

  /** \brief Every map point. */
  pcl::PointCloud<pcl::PointXYZ>::Ptr points() const;
  /** \brief Every map point with the normal (n1) and curvature of its voxel's
   * registration point; Gaussians not yet computed are computed here. */
  pcl::PointCloud<pcl::PointNormal>::Ptr pointsWithNormals();

  /** \brief Computes the Gaussians of target points `refs` (positions `cloud`, kd-tree
   * `tree` on it) that have none final yet; fills `out` (one per ref). */
  void updateGaussians(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                       const pcl::search::KdTree<pcl::PointXYZ>& tree,
                       const std::vector<TargetRef>& refs,
                       PointGaussians& out);

  const GaussianEstimationParams&
  gaussianParams() const
  {
    return gaussian_params_;
  }

private:
  struct Tile
  {
    std::vector<TargetPoint> points;
    Eigen::Vector3i coord;
  };
  std::uint32_t tileFor(const Eigen::Vector3f& p);

  double epsilon_;
  double target_leaf_;
  double tile_size_;
  GaussianEstimationParams gaussian_params_;
  std::vector<Eigen::Vector3f> xyz_; ///< every map point
  std::vector<std::uint32_t> next_;  ///< chain of points in the same epsilon voxel
  VoxelHashMap cells_;               ///< epsilon voxel -> first point
  VoxelHashMap target_voxels_;       ///< target voxel -> index in target_refs_
  std::vector<TargetRef> target_refs_;
  VoxelHashMap tile_index_; ///< tile coordinate -> index in tiles_
  std::vector<Tile> tiles_;
  Eigen::Vector3i tile_min_ = Eigen::Vector3i::Constant(0);
  Eigen::Vector3i tile_max_ = Eigen::Vector3i::Constant(-1);
  std::size_t num_targets_ = 0;
};

} // namespace mapper
} // namespace pcl_penalty_icp
