/**
 * \file cut_map.h
 * \brief The cut map (Babin et al., FSR 2019, section 3.3): the map's registration
 *        points within r_max of the sensor, with their kd-tree and Gaussians,
 *        rebuilt only when the sensor moved far enough.
 */
#pragma once

#include <pcl_penalty_icp/mapper/local_map.h>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief Holds the current cut map. The ball is gathered with radius
 * map.r_max - map_index.rebuild_distance - fallback.max_translation around the sensor
 * (prior) and rebuilt once the sensor moved more than rebuild_distance from where it
 * was built (or after rebuild_max_scans scans), so every target point used lies within
 * r_max of the sensor's final pose (at most fallback.max_translation from the prior)
 * while the kd-tree is built once per rebuild, not once per scan. r_max <= 0: the whole
 * map (no cut). */
class CutMap
{
public:
  CutMap(const MapConfig& map,
         const MapIndexConfig& index,
         const FallbackConfig& fallback);

  /** \brief Rebuilds from `map` if needed for a sensor at `sensor`; returns true when
   * it rebuilt. `force`: rebuild regardless. */
  bool update(LocalMap& map, const Eigen::Vector3d& sensor, bool force = false);

  /** \brief Marks the cut map stale (e.g. after points were inserted far from it). */
  void
  invalidate()
  {
    valid_ = false;
  }

  pcl::PointCloud<pcl::PointXYZ>::ConstPtr
  cloud() const
  {
    return cloud_;
  }
  CutMapTree::ConstPtr
  tree() const
  {
    return tree_;
  }
  PointGaussiansConstPtr
  gaussians() const
  {
    return gaussians_;
  }
  const Eigen::Vector3d&
  centre() const
  {
    return centre_;
  }
  /** \brief The gathering radius (<= 0: whole map). */
  double
  radius() const
  {
    return radius_;
  }
  std::size_t
  size() const
  {
    return cloud_ ? cloud_->size() : 0;
  }
  std::size_t
  rebuilds() const
  {
    return rebuilds_;
  }

private:
  MapIndexConfig index_;
  double radius_ = 0.0;
  bool valid_ = false;
  int scans_since_build_ = 0;
  std::size_t rebuilds_ = 0;
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero();
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud_;
  CutMapTree::Ptr tree_;
  PointGaussiansPtr gaussians_;
  std::vector<TargetRef> refs_;
};

} // namespace mapper
} // namespace pcl_penalty_icp
