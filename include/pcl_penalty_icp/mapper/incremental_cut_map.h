/**
 * \file incremental_cut_map.h
 * \brief The cut map kept up to date one change at a time (Babin et al., FSR 2019,
 *        section 3.3, step 3 without rebuilds): the registration points of the map's
 *        tiles near the sensor, their neighbour search (TargetGrid) and Gaussians,
 *        which the ICP reads in place.
 */
#pragma once

#include <pcl_penalty_icp/mapper/local_map.h>
#include <pcl_penalty_icp/mapper/map_array.h>
#include <pcl_penalty_icp/mapper/mapper_config.h>
#include <pcl_penalty_icp/mapper/spare_buffer.h>
#include <pcl_penalty_icp/mapper/target_grid.h>
#include <pcl_penalty_icp/target_gaussians.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief The registration points of the loaded tiles, in slots of one cloud with one
 * Gaussian per slot and a TargetGrid over the live slots.
 *
 * - Tiles: a tile is loaded once its box comes within r_max + the Gaussian radius of
 *   the sensor and unloaded once it is farther than that plus a quarter tile (so a
 *   sensor moving along the border does not load and unload a tile at every scan).
 *   Loading and unloading cost the tile's own points; nothing else is touched. The
 *   loaded tiles hold about 1.5x the points of the r_max ball (whole tiles); memory
 *   is about 100 bytes per loaded point (the ICP's PointGaussian is 52).
 * - Slots: a freed slot (NaN point, invalid Gaussian) is reused by the next point, so
 *   the cloud, the Gaussians and the grid stay the size of the loaded tiles. The ICP
 *   keeps pointers to all three (setInputTarget, setTargetSearch, setTargetGaussians
 *   once) and reads them in place.
 * - Gaussians (eq. 3) are computed where points are inserted: a new registration
 *   point gets its Gaussian from its k nearest within the Gaussian radius at once, and
 *   each older non-final neighbour it lands in the neighbourhood of counts it; once
 *   the points counted reach a quarter of those its Gaussian was computed from, it is
 *   recomputed (a Gaussian from k points is final). A Gaussian whose ball reaches an
 *   unloaded tile is recomputed when that tile loads.
 * - Publication: new registration points join the search (and get their Gaussians)
 *   at the rebuild's cadence (index.rebuild_distance, index.rebuild_max_scans), not
 *   at once. The scans in between register against the same map, as with the
 *   rebuilt kd-tree, instead of each against the one before it: otherwise each
 *   scan's registration error passes into the next (mini, baseline, 80 scans: ATE
 *   1.39 m filing at once, 0.43 m at the cadence, 0.41 m rebuilding). Filing them
 *   costs only the new points; rebuild_max_scans = 1 files every scan.
 * - Cut: the grid answers only within r_max - fallback.max_translation of the prior
 *   (TargetGrid::setBall), so every target used lies within r_max of the final pose.
 * r_max <= 0: every tile is loaded and the ball is off (no cut). */
class IncrementalCutMap
{
public:
  using Cloud = pcl::PointCloud<pcl::PointXYZ>;

  /** \brief An empty cut map: tiles and radii from `map` and `fallback`, how often the
   * scale is re-measured from `index`, the search's cells from `icp`'s correspondence
   * distance, the Gaussians by `params` with `parallelism`. */
  IncrementalCutMap(const MapConfig& map,
                    const MapIndexConfig& index,
                    const IcpConfig& icp,
                    const FallbackConfig& fallback,
                    const Parallelism& parallelism,
                    const GaussianEstimationParams& params);

  /** \brief Loads and unloads tiles for a sensor (prior) at `sensor` and sets the
   * search ball; returns how many tiles it loaded or unloaded. */
  std::size_t follow(LocalMap& map, const Eigen::Vector3d& sensor);

  /** \brief Queues the registration points the last map.insert() created; once the
   * sensor (`sensor`, the registered pose) moved more than index.rebuild_distance
   * since the last publication, or index.rebuild_max_scans scans were queued, or the
   * search has fewer than fallback.min_correspondences points (too few to register
   * against), publishes them: files those in loaded tiles and in new tiles
   * near `sensor`, and updates the Gaussians. */
  void addInserted(LocalMap& map, const Eigen::Vector3d& sensor);

  const Cloud::Ptr&
  cloud() const
  {
    return cloud_;
  }
  const TargetGrid::Ptr&
  search() const
  {
    return grid_;
  }
  const PointGaussiansPtr&
  gaussians() const
  {
    return gaussians_;
  }
  /** \brief Registration points loaded (live slots). */
  std::size_t
  size() const
  {
    return grid_->size();
  }
  /** \brief The map's squared plane thickness (medianPlaneVariance) over a sample of
   * the loaded Gaussians, recomputed each time the sensor moved rebuild_distance. */
  double
  planeVariance() const
  {
    return plane_variance_;
  }
  std::size_t
  tilesLoaded() const
  {
    return loaded_list_.size();
  }
  std::size_t memoryBytes() const;

private:
  static constexpr std::uint32_t kNoSlot = 0xffffffffu;
  static constexpr std::uint32_t kPending = 0xfffffffeu; ///< slot_of_: not yet filed
  void load(LocalMap& map, std::uint32_t tile, std::vector<std::uint32_t>& todo);
  void unload(LocalMap& map, std::uint32_t tile);
  std::uint32_t addSlot(TargetRef ref, const Eigen::Vector3f& p);
  bool
  isLoaded(std::uint32_t tile) const
  {
    return tile < loaded_.size() && loaded_[tile];
  }
  /** \brief True when every tile the Gaussian ball of p reaches is loaded (or empty).
   */
  bool complete(const LocalMap& map, const Eigen::Vector3f& p) const;
  /** \brief (Re)computes the Gaussians of `slots`; with `neighbours`, also returns
   * each one's neighbour slots (k per slot, kNoSlot past those found). A first
   * Gaussian's normal faces its slot's entry of `viewpoints` (given) or `viewpoint`,
   * a recomputed one keeps its side (orientAsBefore). */
  void compute(LocalMap& map,
               const std::vector<std::uint32_t>& slots,
               std::vector<std::uint32_t>* neighbours,
               const Eigen::Vector3f& viewpoint,
               const std::vector<Eigen::Vector3f>* viewpoints = nullptr);
  /** \brief Files the pending registration points and updates the Gaussians. */
  void publish(LocalMap& map, const Eigen::Vector3d& sensor);
  void updateScale(const Eigen::Vector3d& sensor);

  double load_radius_;      ///< <= 0: every tile
  double unload_radius_;    ///< <= 0: never
  double ball_radius_;      ///< <= 0: no ball
  std::size_t min_points_;  ///< fallback.min_correspondences: fewer, publish at once
  double publish_distance_; ///< m: index.rebuild_distance
  int publish_scans_;       ///< index.rebuild_max_scans
  int scans_since_scale_ = 0;
  GaussianEstimationParams params_;
  Parallelism parallelism_;
  Cloud::Ptr cloud_;
  PointGaussiansPtr gaussians_;
  TargetGrid::Ptr grid_;
  float gaussian_reach_;            ///< m: the Gaussian radius
  std::vector<TargetRef> slot_ref_; ///< slot -> registration point
  // The next buffers of the slot arrays, touched a slice per scan (spare_buffer.h).
  SpareBuffer<Cloud::VectorType> spare_points_;
  SpareBuffer<PointGaussians> spare_gaussians_;
  SpareBuffer<std::vector<TargetRef>> spare_refs_;
  MapArray<std::uint32_t> slot_of_; ///< registration point -> slot (kNoSlot)
  std::vector<std::uint32_t> free_; ///< free slots, reused last-freed first
  std::vector<char> loaded_;        ///< per tile
  std::vector<std::uint32_t> loaded_list_;
  std::vector<std::uint32_t> incomplete_; ///< slots whose Gaussian ball is cut
  std::vector<std::uint32_t> fresh_;      ///< per slot: epoch_ when filed last insert
  std::uint32_t epoch_ = 0;
  std::vector<TargetRef> pending_; ///< inserted since the last publication
  std::vector<Eigen::Vector3f> pending_sensors_; ///< the sensor that inserted each
  int scans_pending_ = 0;
  std::size_t published_tiles_ = 0; ///< the map's tiles at the last publication
  Eigen::Vector3d publish_centre_ = Eigen::Vector3d::Zero();
  double plane_variance_ = 0.0;
  bool have_scale_ = false;
  Eigen::Vector3d scale_centre_ = Eigen::Vector3d::Zero();
};

} // namespace mapper
} // namespace pcl_penalty_icp
