#include <pcl_penalty_icp/mapper/cut_map.h>

#include <algorithm>

namespace pcl_penalty_icp {
namespace mapper {

CutMap::CutMap(const MapConfig& map,
               const MapIndexConfig& index,
               const FallbackConfig& fallback)
: index_(index)
{
  // Every point used must lie within r_max of the sensor's final pose: the sensor
  // moves up to rebuild_distance (by the prior) before the next gather, and the final
  // pose lies within fallback.max_translation of the prior (else it is the prior).
  radius_
      = map.r_max > 0.0
            ? std::max(map.r_max - index.rebuild_distance - fallback.max_translation,
                       0.5 * map.r_max)
            : 0.0;
}

bool
CutMap::update(LocalMap& map, const Eigen::Vector3d& sensor, bool force)
{
  ++scans_since_build_;
  const bool moved = (sensor - centre_).norm() > index_.rebuild_distance;
  const bool stale = scans_since_build_ >= index_.rebuild_max_scans;
  if (valid_ && !force && !moved && !stale)
    return false;
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  map.gatherTarget(sensor, radius_, *cloud, refs_);
  auto tree = pcl::make_shared<CutMapTree>();
  auto gaussians = pcl::make_shared<PointGaussians>();
  if (!cloud->empty()) {
    tree->setInputCloud(cloud);
    map.updateGaussians(*cloud, *tree, refs_, sensor, radius_, *gaussians);
  }
  cloud_ = cloud;
  tree_ = tree;
  gaussians_ = gaussians;
  centre_ = sensor;
  valid_ = true;
  scans_since_build_ = 0;
  ++rebuilds_;
  return true;
}

} // namespace mapper
} // namespace pcl_penalty_icp
