/**
 * \file local_map.h
 * \brief The map's spatial index (Babin et al., FSR 2019, section 3.3, step 3):
 *        epsilon insertion into a voxel hash, and the registration points (one per
 *        `target_leaf` voxel, with their Gaussians) kept in tiles so that the cut
 *        map within r_max is gathered in time proportional to its own size.
 */
#pragma once

#include <pcl_penalty_icp/mapper/cut_map_tree.h>
#include <pcl_penalty_icp/mapper/mapper_config.h>
#include <pcl_penalty_icp/target_gaussians.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <vector>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief Open-addressing hash map from 64-bit voxel keys to 32-bit values (linear
 * probing, grows at load 0.8) in 8 bytes per slot: the value and a 32-bit tag of the
 * key's hash. The key itself is not stored: a tag match is confirmed with
 * `key_of(value)`, the key of the element a value names (e.g. the voxel of a point). */
class VoxelHashMap
{
public:
  static constexpr std::uint32_t kNone = 0xffffffffu;
  /** \brief The value stored for `key`, or kNone. */
  template <typename KeyOf>
  std::uint32_t
  find(std::uint64_t key, const KeyOf& key_of) const
  {
    if (slots_.empty())
      return kNone;
    const std::uint32_t tag = tagOf(key);
    for (std::size_t i = tag >> shift_;; i = (i + 1) & mask_) {
      const std::uint64_t s = slots_[i];
      if (s == kEmptySlot)
        return kNone;
      const auto value = static_cast<std::uint32_t>(s);
      if (static_cast<std::uint32_t>(s >> 32) == tag && key_of(value) == key)
        return value;
    }
  }
  /** \brief Sets key -> value (inserting or overwriting); value != kNone. */
  template <typename KeyOf>
  void
  set(std::uint64_t key, std::uint32_t value, const KeyOf& key_of)
  {
    if ((size_ + 1) * 5 > slots_.size() * 4)
      grow();
    const std::uint32_t tag = tagOf(key);
    for (std::size_t i = tag >> shift_;; i = (i + 1) & mask_) {
      const std::uint64_t s = slots_[i];
      if (s == kEmptySlot) {
        ++size_;
        slots_[i] = slotOf(tag, value);
        return;
      }
      if (static_cast<std::uint32_t>(s >> 32) == tag
          && key_of(static_cast<std::uint32_t>(s)) == key) {
        slots_[i] = slotOf(tag, value);
        return;
      }
    }
  }
  std::size_t
  size() const
  {
    return size_;
  }
  std::size_t
  memoryBytes() const
  {
    return slots_.capacity() * sizeof(std::uint64_t);
  }

private:
  static constexpr std::uint64_t kEmptySlot = ~std::uint64_t(0);
  static std::uint32_t tagOf(std::uint64_t key);
  static std::uint64_t
  slotOf(std::uint32_t tag, std::uint32_t value)
  {
    return (std::uint64_t(tag) << 32) | value;
  }
  /// Doubles the table; slots are placed by the top bits of their tag, so no key is
  /// needed to move them.
  void grow();
  std::vector<std::uint64_t> slots_;
  std::size_t size_ = 0;
  std::size_t mask_ = 0;
  int shift_ = 32; ///< 32 - log2(number of slots)
};

/** \brief Packs integer voxel coordinates (21 bits each, signed) into one key. */
std::uint64_t voxelKey(std::int64_t ix, std::int64_t iy, std::int64_t iz);

/** \brief Index of a registration point of the map (into LocalMap's target points). */
using TargetRef = std::uint32_t;

/** \brief No map point (end of a chain). */
constexpr std::uint32_t kNoPoint = 0xffffffffu;

/** \brief One registration point of the map in 32 bytes: the index of its map point
 * (the position), the chain of the map points in its voxel, and its Gaussian stored
 * compactly (eigenvectors as a 16-bit unit
 * quaternion, float eigenvalues). The Gaussian is computed from the registration
 * points around it when it is part of a cut map; it is final once computed from a
 * full neighbourhood (k points), and otherwise recomputed only once the registration
 * points around it grew by a quarter (see LocalMap::updateGaussians). */
struct TargetPoint
{
  /** \brief The map point (position) of this registration point. */
  std::uint32_t
  point() const
  {
    return point_and_final_ & ~kFinalBit;
  }
  /** \brief True once the Gaussian came from a full neighbourhood (never recomputed).
   */
  bool
  final() const
  {
    return (point_and_final_ & kFinalBit) != 0;
  }
  /** \brief True when a valid Gaussian is stored. */
  bool
  valid() const
  {
    return eigenvalues_[0] > 0.f;
  }
  /** \brief Stores `g` (invalid: cleared), marking it final or not. */
  void setGaussian(const PointGaussian& g, bool final);
  /** \brief The stored Gaussian (eigenvectors re-orthonormalised from the quaternion;
   * invalid when none is stored). */
  PointGaussian gaussian() const;
  /** \brief The surface normal n1, oriented upwards (z >= 0). */
  Eigen::Vector3f normal() const;
  /** \brief l1 / (l1 + l2 + l3). */
  float
  curvature() const
  {
    return eigenvalues_[0] / (eigenvalues_[0] + eigenvalues_[1] + eigenvalues_[2]);
  }

  static constexpr std::uint32_t kFinalBit = 0x80000000u;
  static constexpr std::uint32_t kNever = 0xffffffffu;
  std::uint32_t point_and_final_ = 0;
  std::uint32_t head_ = kNoPoint; ///< last map point of its voxel (chain via next)
  /// Registration points counted around it when last computed (kNever: recompute).
  std::uint32_t computed_count_ = kNever;
  std::int16_t quaternion_[4] = {0, 0, 0, 0}; ///< x, y, z, w times 32767
  float eigenvalues_[3] = {0.f, 0.f, 0.f};    ///< 0: no valid Gaussian
};

/** \brief The map: every inserted point (float xyz, epsilon apart) and, per tile, the
 * registration points.
 *
 * Insertion (epsilon): a point is inserted only if no map point lies within epsilon.
 * The map points are chained per `target_leaf` voxel (the first point of a voxel is
 * its registration point), so the test walks the chains of the one to eight voxels
 * the epsilon ball touches; its cost does not depend on the map size.
 * Memory: 16 bytes per point (xyz + chain link); per registration point (one per
 * occupied target voxel) 32 bytes (TargetPoint + its index in its tile) and an 8-byte
 * hash slot at load 0.4-0.8; the tiles and the change cells are small. */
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
  target(TargetRef ref)
  {
    return targets_[ref];
  }
  const TargetPoint&
  target(TargetRef ref) const
  {
    return targets_[ref];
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
  /** \brief Bytes allocated by the map (points, hashes, tiles, target points). */
  std::size_t memoryBytes() const;

  /** \brief Every map point. */
  pcl::PointCloud<pcl::PointXYZ>::Ptr points() const;
  /** \brief Every map point with the normal (n1) and curvature of its voxel's
   * registration point; Gaussians not yet computed are computed here. */
  pcl::PointCloud<pcl::PointNormal>::Ptr pointsWithNormals();

  /** \brief Computes the Gaussians of target points `refs` (positions `cloud`, kd-tree
   * `tree` on it, gathered within `radius` of `centre`, radius <= 0: the whole map)
   * that have none final yet and whose neighbourhood changed since they were last
   * computed (the registration points in the change cells around it grew by a
   * quarter, or it was near the gathering sphere); fills `out` (one per ref). */
  void updateGaussians(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                       const CutMapTree& tree,
                       const std::vector<TargetRef>& refs,
                       const Eigen::Vector3d& centre,
                       double radius,
                       PointGaussians& out);

  const GaussianEstimationParams&
  gaussianParams() const
  {
    return gaussian_params_;
  }

private:
  struct Tile
  {
    std::vector<TargetRef> targets;
    Eigen::Vector3i coord;
  };
  std::uint32_t tileFor(const Eigen::Vector3f& p);
  std::uint64_t targetKey(const Eigen::Vector3f& p) const;
  /** \brief Counts a new registration point at p in its change cell. */
  void touch(const Eigen::Vector3f& p);
  /** \brief Registration points ever added in the change cells p's Gaussian
   * neighbourhood can reach. */
  std::uint32_t touched(const Eigen::Vector3f& p) const;

  double epsilon_;
  double target_leaf_;
  double tile_size_;
  GaussianEstimationParams gaussian_params_;
  std::vector<Eigen::Vector3f> xyz_; ///< every map point
  std::vector<std::uint32_t> next_;  ///< chain of points in the same target voxel
  VoxelHashMap target_voxels_;       ///< target voxel -> its target point
  std::vector<TargetPoint> targets_;
  VoxelHashMap tile_index_; ///< tile coordinate -> index in tiles_
  std::vector<Tile> tiles_;
  Eigen::Vector3i tile_min_ = Eigen::Vector3i::Constant(0);
  Eigen::Vector3i tile_max_ = Eigen::Vector3i::Constant(-1);
  /// Change cells (twice the Gaussian radius): how many registration points were
  /// added in each.
  struct Touched
  {
    Eigen::Vector3i coord;
    std::uint32_t count;
  };
  double touch_size_;
  std::vector<Touched> touched_;
  VoxelHashMap touched_index_;
};

} // namespace mapper
} // namespace pcl_penalty_icp
